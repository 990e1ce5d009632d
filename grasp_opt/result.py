"""The planner's result: a grasp (or the reason there is none), its score and how it was found."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from grasp_opt.plan import GraspPlan

if TYPE_CHECKING:  # pragma: no cover
    from grasp_opt.approach import ApproachDiagnostics

__all__ = ["NO_GRASP_CAUSES", "GraspResult"]

#: What :attr:`GraspResult.cause` can be when there is no grasp: no horizontal support plane in the world frame,
#: nothing standing on the support (or a target mask with no 3-D point), no feasible configuration, or none
#: with a collision-free pre-grasp and path.
NO_GRASP_CAUSES = ("no_support_plane", "no_target", "no_feasible_grasp", "no_path")


@dataclass
class GraspResult:
    """Outcome of :meth:`GraspPlanner.plan`. ``status`` is ``"ok"`` or ``"no_grasp"`` (then ``reason`` says
    why and the grasp fields are None; ``cause`` is the reason's kind, one of :data:`NO_GRASP_CAUSES`). Poses
    are ``transform_hand_to_world`` (4x4, m); ``path`` holds joint waypoints (arm joints) from the robot's home
    to the pre-grasp, collision-checked against the cloud.

    ``approach``: how the chosen grasp's path was found (:class:`~grasp_opt.approach.ApproachDiagnostics`:
    planner, status, time, length in rad, whether the straight segment was blocked); ``approach_attempts``:
    the same for every grasp whose pre-grasp IK succeeded, in the order tried (the failed ones say why).

    ``method`` is the method asked for; ``fallback`` names the method whose configurations answered instead
    (``geometric`` falls back to ``"paper"`` where its rule proposes nothing; ``diagnostics["fallback"]`` says
    why), None when the method answered itself. :meth:`summary` shows both (``geometric -> paper``).
    """

    status: str
    method: str
    reason: str | None = None
    cause: str | None = None  # one of NO_GRASP_CAUSES when status is "no_grasp"
    fallback: str | None = None  # the method that answered in place of ``method``
    theta: np.ndarray | None = None
    transform_hand_to_world: np.ndarray | None = None
    theta_pregrasp: np.ndarray | None = None
    path: np.ndarray | None = None
    score: float | None = None  # log P(y=1 | theta, R) + log P(y=1 | theta, I)
    log_p_cloud: float | None = None
    log_p_image: float | None = None
    features: dict[str, float] = field(default_factory=dict)
    candidates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    candidate_source: str = ""
    n_samples: int = 0
    n_feasible: int = 0
    rejected: dict[str, int] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)  # stage -> seconds
    diagnostics: dict = field(default_factory=dict)  # the method's report (e.g. "refinement": solver status, ...)
    approach: ApproachDiagnostics | None = None
    approach_attempts: list[ApproachDiagnostics] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def plan(self):
        """The :class:`~grasp_opt.plan.GraspPlan` to execute, or None when there is no grasp."""
        if not self.ok or self.theta_pregrasp is None or self.path is None:
            return None
        return GraspPlan(self.theta, self.theta_pregrasp, self.path, self.transform_hand_to_world, self.approach)

    @property
    def method_used(self) -> str:
        """``method``, or ``"<method> -> <fallback>"`` where another method answered for it."""
        return self.method if self.fallback is None else f"{self.method} -> {self.fallback}"

    def summary(self) -> str:
        if not self.ok:
            return f"no grasp ({self.method_used}): {self.reason}"
        c = self.transform_hand_to_world[:3, 3]
        why = self.diagnostics.get("fallback", {}).get("why") if self.fallback else None
        return (
            f"grasp ({self.method_used}{f': {why}' if why else ''}) at ({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m, "
            f"score {self.score:.3f} "
            f"(cloud {self.log_p_cloud:.3f}, image {self.log_p_image:.3f}); {self.n_feasible}/{self.n_samples} "
            f"samples feasible; {sum(self.timings.values()):.2f} s"
        )
