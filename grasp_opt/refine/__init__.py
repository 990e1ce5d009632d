"""Refinement of sampled grasps with CasADi + IPOPT (DESIGN.md section 5): the fixed-size neighbourhood of a
seed (:mod:`~grasp_opt.refine.neighbourhood`) and the cached symbolic problem (:mod:`~grasp_opt.refine.problem`).
The method that uses them is :mod:`grasp_opt.methods.refinement`.

Contract: depends on :mod:`grasp_opt.perception` and :mod:`grasp_opt.score` only; a method calls it.
"""

from grasp_opt.refine.neighbourhood import Neighbourhood, NeighbourhoodSizes
from grasp_opt.refine.problem import (
    LinkSphere,
    RefinementProblem,
    RefineOptions,
    RefineOutcome,
    link_spheres,
    refinement_problem,
    smooth_feature_function,
)

__all__ = [
    "LinkSphere",
    "Neighbourhood",
    "NeighbourhoodSizes",
    "RefineOptions",
    "RefineOutcome",
    "RefinementProblem",
    "link_spheres",
    "refinement_problem",
    "smooth_feature_function",
]
