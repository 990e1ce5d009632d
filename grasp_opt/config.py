"""The planner's settings (:class:`PlannerConfig`); distances in metres."""

from __future__ import annotations

from dataclasses import dataclass, field

from grasp_opt.methods.clearance import COLLISION_MARGIN_M, OCTREE_RESOLUTION_M
from grasp_opt.methods.sampler import SamplerConfig

__all__ = ["PlannerConfig"]


@dataclass(frozen=True)
class PlannerConfig:
    """Budgets and clearances of :class:`~grasp_opt.planner.GraspPlanner`.

    ``image_candidates``: take the hand centres from the image classifier when the model has one and the
    observation has an image (the paper); False draws them from the cloud alone (farthest-point sampling),
    as labelling does before any classifier exists.

    ``approach_planner``: the approach planner from the robot's start to the pre-grasp, by name
    (:func:`grasp_opt.approach.approach_planner_names`: ``straight``, ``rrt_connect``); it gets
    a budget of ``approach_max_checks`` state checks per grasp tried and checks its joint segments every
    ``approach_resolution`` radians (L2 joint step). ``table_obstacle``: keep the arm out of a box under the
    perceived support surface on the way (:func:`grasp_opt.approach.support_obstacle`).
    """

    n_candidates: int = 12
    n_samples: int = 240  # the default budget: sampling attempts
    collision_margin: float = COLLISION_MARGIN_M  # [m] non-finger links vs the cloud
    octree_resolution: float = OCTREE_RESOLUTION_M  # [m]
    path_checks: int = 15  # at least this many configurations checked along a straight home -> pre-grasp segment
    approach_planner: str = "rrt_connect"
    approach_max_checks: int = 20_000  # state checks per grasp tried; spending them is the approach status `no_path`
    approach_resolution: float = 0.05  # [rad] L2 joint step between checked states on the approach path
    table_obstacle: bool = True
    max_plan_attempts: int = 8  # best samples tried for a plan
    fingers_clear_at_grasp: bool = False  # also keep the open fingers out of the (denoised) cloud at the grasp
    image_candidates: bool = True
    sampler: SamplerConfig = field(default_factory=SamplerConfig)
