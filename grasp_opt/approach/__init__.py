"""The family of approach planners, chosen by name (:func:`get_approach_planner`;
:func:`approach_planner_names` lists them): how the arm gets from its current configuration to the pre-grasp.

One file per planner: :mod:`~grasp_opt.approach.straight` (``straight``: the straight joint segment or
nothing), :mod:`~grasp_opt.approach.rrt_connect` (``rrt_connect``: the straight segment where valid, else
OMPL RRTConnect + simplification). A new planner derives from :class:`ApproachPlanner` and registers with
:func:`register_approach_planner`. :func:`support_obstacle` gives the table box below the perceived support.

Contract: an :class:`ApproachProblem` (start, goal, the collision checker against the cloud) in, an
:class:`ApproachOutcome` (a joint path or a status, with diagnostics) out; depends on
:mod:`grasp_opt.perception` and OMPL only, never on a score or a method. See docs/architecture.md.
"""

from grasp_opt.approach.family import (
    APPROACH_STATUSES,
    ApproachDiagnostics,
    ApproachOutcome,
    ApproachPlanner,
    ApproachProblem,
    JointSpaceValidity,
    path_length,
)
from grasp_opt.approach.registry import approach_planner_names, get_approach_planner, register_approach_planner
from grasp_opt.approach.rrt_connect import RRTConnect
from grasp_opt.approach.straight import Straight
from grasp_opt.approach.table import support_obstacle

for _planner in (Straight, RRTConnect):  # the built-in planners, in the order they are listed
    register_approach_planner(_planner)

__all__ = [
    "APPROACH_STATUSES",
    "ApproachDiagnostics",
    "ApproachOutcome",
    "ApproachPlanner",
    "ApproachProblem",
    "JointSpaceValidity",
    "RRTConnect",
    "Straight",
    "approach_planner_names",
    "get_approach_planner",
    "path_length",
    "register_approach_planner",
    "support_obstacle",
]
