"""The approach-planner family: the query (:class:`ApproachProblem`), what a planner returns
(:class:`ApproachOutcome` with its :class:`ApproachDiagnostics`), the joint-space validity test
(:class:`JointSpaceValidity`) and the base class every planner derives from (:class:`ApproachPlanner`).

An approach planner finds a collision-free path of the arm joints (radians; a prismatic joint in metres) from
the robot's current configuration to the pre-grasp, with the hand dofs held at the grasp's pre-shape. Every
state on it is valid for :class:`JointSpaceValidity` (every link against the perceived cloud's octree and the
table, with the link margins, and no self-collision), and every segment is checked at ``resolution_rad``
(the L2 norm of the joint step between checked states, as OMPL's discrete motion validator measures it).
Failing to find a path is an outcome (``status`` ``no_path`` / ``invalid_start`` / ``invalid_goal``),
never an exception.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from grasp_opt.errors import PlannerInputError

if TYPE_CHECKING:  # pragma: no cover
    from kinematics import CollisionChecker

__all__ = [
    "APPROACH_STATUSES",
    "ApproachDiagnostics",
    "ApproachOutcome",
    "ApproachPlanner",
    "ApproachProblem",
    "JointSpaceValidity",
    "path_length",
    "segment_states",
]

APPROACH_STATUSES = ("ok", "no_path", "invalid_start", "invalid_goal", "safety_time_limit")


def path_length(path: np.ndarray) -> float:
    """Sum of the L2 norms of the joint steps of ``path`` ``(K, n)`` (rad)."""
    path = np.asarray(path, dtype=np.float64)
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))) if len(path) > 1 else 0.0


def segment_states(q0: np.ndarray, q1: np.ndarray, resolution_rad: float) -> np.ndarray:
    """The interior states ``(m, n)`` of the straight joint segment ``q0 -> q1`` that a motion check tests:
    evenly spaced, at most ``resolution_rad`` (L2, rad) apart, endpoints excluded (they are checked as
    states)."""
    q0, q1 = np.asarray(q0, dtype=np.float64), np.asarray(q1, dtype=np.float64)
    steps = int(np.ceil(np.linalg.norm(q1 - q0) / resolution_rad))
    s = np.arange(1, steps) / max(steps, 1)
    return q0 + s[:, None] * (q1 - q0)


class JointSpaceValidity:
    """Whether arm configurations are collision-free: ``checker`` (every link against the obstacles: the
    cloud's octree and the table) and the robot's self-collision pairs, with the hand dofs fixed at
    ``hand`` (the grasp's pre-shape). Counts the states it checks (:attr:`n_checks`)."""

    def __init__(self, checker: CollisionChecker, hand: np.ndarray):
        self.checker = checker
        self.robot = checker.robot
        self.n_arm = self.robot.n_arm
        self._theta = np.zeros(self.robot.dof)
        self._theta[self.n_arm :] = np.asarray(hand, dtype=np.float64)
        self.n_checks = 0

    def __call__(self, q_arm) -> bool:
        """True when the arm at ``q_arm`` (``n_arm`` joints) is clear of the obstacles and of itself."""
        self.n_checks += 1
        theta = self._theta
        theta[: self.n_arm] = q_arm
        if self.checker.check(theta, stop_at_first=True).in_collision:
            return False
        return not self.checker.check_self(theta).in_collision

    def why_invalid(self, q_arm) -> str:
        """The colliding pairs at ``q_arm`` as text (for diagnostics)."""
        theta = self._theta.copy()
        theta[: self.n_arm] = q_arm
        pairs = self.checker.check(theta).pairs + self.checker.check_self(theta).pairs
        return ", ".join(f"{a}/{b}" for a, b in pairs[:4]) or "clear"

    def segment_clear(self, q0, q1, resolution_rad: float) -> bool:
        """Every interior state of ``q0 -> q1`` at ``resolution_rad`` is valid (the endpoints are not
        re-checked)."""
        return all(self(q) for q in segment_states(q0, q1, resolution_rad))


@dataclass(frozen=True)
class ApproachProblem:
    """A joint-space query: ``start`` -> ``goal`` (``(n_arm,)``, rad), within ``lower``/``upper``, every state
    valid for ``validity``, segments checked every ``resolution_rad`` (L2, rad); a sampling planner's budget is
    ``max_checks`` state-validity checks (a count, so the same query gives the same path under any load), and
    ``safety_time_s`` (s) only guards against a hung query (it ends with the status ``safety_time_limit``);
    ``seed`` makes a sampling planner deterministic. ``straight_min_states``: the straight segment is checked
    at no fewer states than this, endpoints included (``PlannerConfig.path_checks``)."""

    start: np.ndarray
    goal: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    validity: JointSpaceValidity
    resolution_rad: float = 0.05
    max_checks: int = 20_000
    seed: int = 0
    straight_min_states: int = 2
    safety_time_s: float = 60.0

    def __post_init__(self) -> None:
        n = len(np.atleast_1d(self.start))
        for name in ("start", "goal", "lower", "upper"):
            v = np.asarray(getattr(self, name), dtype=np.float64)
            if v.shape != (n,) or not np.all(np.isfinite(v)):
                raise PlannerInputError(f"ApproachProblem.{name} must be {n} finite joint values; got {v.shape}")
            object.__setattr__(self, name, v)
        if not (np.isfinite(self.resolution_rad) and self.resolution_rad > 0):
            raise PlannerInputError(f"resolution_rad must be a positive joint step (rad); got {self.resolution_rad}")
        if (
            isinstance(self.max_checks, bool)
            or not isinstance(self.max_checks, int | np.integer)
            or self.max_checks < 1
        ):
            raise PlannerInputError(f"max_checks must be a positive count of state checks; got {self.max_checks!r}")
        if not (np.isfinite(self.safety_time_s) and self.safety_time_s > 0):
            raise PlannerInputError(f"safety_time_s must be a positive time (s); got {self.safety_time_s}")

    @property
    def n(self) -> int:
        return len(self.start)


@dataclass(frozen=True)
class ApproachDiagnostics:
    """How the approach path was found (or not).

    - ``planner``: the planner asked for (its registry name); ``used``: what produced the path (``straight``
      when the straight joint segment was valid, else the planner's name; ``""`` without a path);
    - ``status``: one of :data:`APPROACH_STATUSES` (``no_path``: the planner spent its ``max_checks`` or gave up;
      ``safety_time_limit``: the query ran past ``safety_time_s``);
    - ``time_s``: wall time of the whole query (s); ``path_length_rad``: sum of the L2 joint steps (rad,
      NaN without a path); ``straight_blocked``: whether the straight segment was in collision (None when
      it was not tested: invalid start or goal); ``n_waypoints``; ``n_state_checks``: states checked;
      ``detail``: a sentence for a failure.
    """

    planner: str
    used: str
    status: str
    time_s: float
    path_length_rad: float
    straight_blocked: bool | None
    n_waypoints: int
    n_state_checks: int
    detail: str = ""

    def __post_init__(self) -> None:
        if self.status not in APPROACH_STATUSES:
            raise PlannerInputError(f"unknown approach status {self.status!r}; known: {', '.join(APPROACH_STATUSES)}")

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class ApproachOutcome:
    """``path``: joint waypoints ``(K >= 2, n_arm)`` from the start to the goal (exactly), None unless ok."""

    path: np.ndarray | None
    diagnostics: ApproachDiagnostics

    @property
    def ok(self) -> bool:
        return self.diagnostics.ok and self.path is not None


class ApproachPlanner(ABC):
    """An approach planner: subclasses set :attr:`name` and implement :meth:`solve`; register them with
    :func:`grasp_opt.approach.register_approach_planner` to choose them by name
    (``PlannerConfig.approach_planner``)."""

    name: ClassVar[str]
    summary: ClassVar[str] = ""

    @abstractmethod
    def solve(self, problem: ApproachProblem) -> ApproachOutcome:
        """A valid path for ``problem``, or an outcome whose status says why there is none."""
