"""Approach planners by name: :func:`register_approach_planner`, :func:`get_approach_planner`,
:func:`approach_planner_names`."""

from __future__ import annotations

from grasp_opt.approach.family import ApproachPlanner
from grasp_opt.errors import PlannerInputError
from grasp_opt.registry import Registry

__all__ = ["approach_planner_names", "get_approach_planner", "register_approach_planner"]

APPROACH_PLANNERS: Registry[ApproachPlanner] = Registry(
    ApproachPlanner,
    "approach planner",
    "known approach planners",
    PlannerInputError,
    hint=" (set PlannerConfig.approach_planner)",
)

register_approach_planner = APPROACH_PLANNERS.register
approach_planner_names = APPROACH_PLANNERS.names
get_approach_planner = APPROACH_PLANNERS.get
