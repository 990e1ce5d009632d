"""The grasp-method family: what a method gets (:class:`PlanContext`), what it returns (:class:`ScoredGrasps`),
and the base class every method derives from (:class:`GraspMethod`).

A method turns the plan context built from one observation into scored, checked configurations: each theta
is IK-feasible and clear of the cloud at the grasp (the checks of the method), with its score
log P(y=1 | theta, R) + log P(y=1 | theta, I). The planner then tries them best first for a pre-grasp and a
path (:meth:`grasp_opt.planner.GraspPlanner.plan_path`); labelling executes them.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from grasp_opt.methods.candidates import Candidates
from grasp_opt.perception.cloud import CloudIndex, PreparedCloud
from grasp_opt.score.features import robot_features
from grasp_opt.score.image_features import image_feature_names
from grasp_opt.score.image_term import ImageTerm

if TYPE_CHECKING:  # pragma: no cover
    from grasp_opt.config import PlannerConfig
    from grasp_opt.score.features import HandGeometry
    from grasp_opt.score.model import GraspModel
    from kinematics import CollisionChecker, Robot

__all__ = ["GraspMethod", "ScoredGrasps", "PlanContext"]


@dataclass
class PlanContext:
    """What the planner builds from one observation, once, and hands to a method.

    ``checker``: the non-finger links (and the fingers when the config says so) against the denoised cloud
    with the clearance margin, for the grasp and the straight approach; ``path_checker``: every link against
    the same octree, for the path from the robot's start. ``approach_checker``: where a method sets one, a
    second check of the straight approach and the grasp, beside ``checker`` (``geometric``'s: every link, fingers
    included, against its neighbours' points, ``grasp_opt.methods.geometric.neighbours_of``, so that the open fingers
    keep out of them); None: ``checker`` alone. ``score_index``: where a method sets one, the feature index the
    learned score reads when a refinement climbs it (``geometric``'s: the cloud less the target's neighbours, the
    view of one object on a table the score was trained on); None: the cloud's own index.
    """

    robot: Robot
    model: GraspModel
    hand: HandGeometry
    config: PlannerConfig
    cloud: PreparedCloud
    image: ImageTerm
    checker: CollisionChecker
    path_checker: CollisionChecker
    rng: np.random.Generator
    budget: int
    seed: int
    timings: dict[str, float] = field(default_factory=dict)
    approach_checker: CollisionChecker | None = None
    score_index: CloudIndex | None = None


@dataclass
class ScoredGrasps:
    """Configurations a method proposes for one observation, with their scores (natural log).

    Rows are aligned: ``theta`` ``(S, dof)``, ``transform_hand_to_world`` ``(S, 4, 4)``, ``log_p_cloud``,
    ``log_p_image`` ``(S,)``, ``features`` ``(S, F)`` (None for methods without 3-D features). ``path_seeds``:
    the seed of the pre-grasp IK when each row is planned (default ``seed + rank``). ``priority``: a method's
    own ranking (higher first) where it does not rank by the score. ``reason``: why there is no row, when there
    is none, and ``cause`` its kind (:data:`grasp_opt.result.NO_GRASP_CAUSES`; None: ``"no_feasible_grasp"``).
    ``fallback``: the method whose rows these are where the method asked for handed over (``geometric`` to
    ``"paper"``). ``diagnostics``: what the method reports about how it got the rows. ``max_backoff_m``: how far
    (m) a later refinement may move each row's hand centre back along its approach axis (the hand frame's x), inf
    where it is free (None: every row free). ``refinable``: which rows a later refinement may move at all (None:
    every row). ``moved_row_check``: the method's own test of a moved row, ``(row, theta) -> str | None`` (why the
    configuration ``theta`` no longer passes it, or None), which a later refinement applies to every step it
    takes (None: no such test).
    """

    method: str
    theta: np.ndarray
    transform_hand_to_world: np.ndarray
    log_p_cloud: np.ndarray
    log_p_image: np.ndarray
    features: np.ndarray | None
    feature_names: list[str]
    candidates: Candidates
    context: PlanContext
    n_samples: int = 0
    rejected: dict[str, int] = field(default_factory=dict)
    path_seeds: np.ndarray | None = None
    max_plan_attempts: int | None = None
    reason: str | None = None
    diagnostics: dict = field(default_factory=dict)  # method-specific data (e.g. "refinement": per-seed solves)
    priority: np.ndarray | None = None  # (S,) a method's own ranking, higher first (``geometric``); else the score
    cause: str | None = None  # the kind of ``reason`` (NO_GRASP_CAUSES), None for "no_feasible_grasp"
    fallback: str | None = None  # the method that answered in place of ``method``
    max_backoff_m: np.ndarray | None = None  # (S,) refinement's bound on each row's back-off along its approach (m)
    refinable: np.ndarray | None = None  # (S,) bool: the rows a later refinement may move (None: every row)
    moved_row_check: Callable[[int, np.ndarray], str | None] | None = field(default=None, repr=False)

    @classmethod
    def empty(cls, method: str, ctx: PlanContext, reason: str, cause: str | None = None) -> ScoredGrasps:
        """No row, and why: what the planner returns for a cloud no method can grasp in."""
        names = ctx.model.grasp_score.feature_names
        none = Candidates(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), "none")
        return cls(
            method,
            np.zeros((0, ctx.robot.dof)),
            np.zeros((0, 4, 4)),
            np.zeros(0),
            np.zeros(0),
            np.zeros((0, len(names))),
            names,
            none,
            ctx,
            reason=reason,
            cause=cause,
        )

    def __len__(self) -> int:
        return len(self.theta)

    @property
    def score(self) -> np.ndarray:
        """log P(y=1 | theta, R) + log P(y=1 | theta, I), ``(S,)``."""
        return self.log_p_cloud + self.log_p_image

    def order(self) -> np.ndarray:
        """Row indices best first: by ``priority`` where the method sets one, else by the score (stable: ties
        keep the method's order)."""
        key = self.score if self.priority is None else self.priority
        return np.argsort(-key, kind="stable")

    def features_of(self, theta: np.ndarray) -> np.ndarray:
        """The 3-D features ``(n, F)`` of any configurations ``theta`` ``(n, dof)`` in this plan context (e.g.
        perturbed copies of the rows), with the planner's prepared cloud."""
        return robot_features(self.context.robot, self.context.cloud.index, theta)

    def image_features_at(self, points: np.ndarray) -> np.ndarray:
        """The image features ``(n, F)`` (the current version's) at world points' pixels (the hand centres'); NaN
        rows outside the image, and everywhere when the observation has no image."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if not self.context.image.has_image:
            return np.full((len(points), len(image_feature_names())), np.nan)
        return self.context.image.features(points)

    def features_dict(self, i: int) -> dict[str, float]:
        if self.features is None:
            return {}
        return dict(zip(self.feature_names, map(float, self.features[i]), strict=True))


class GraspMethod(ABC):
    """A grasp method: subclasses set :attr:`name` and implement :meth:`propose`; register them with
    :func:`grasp_opt.methods.register_method` to choose them by name."""

    name: ClassVar[str]
    summary: ClassVar[str] = ""

    def n_candidates(self, config: PlannerConfig) -> int:
        """How many candidate hand centres the method wants."""
        return config.n_candidates

    @abstractmethod
    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        """Scored, checked configurations around ``candidates``; an empty result carries its ``reason``."""
