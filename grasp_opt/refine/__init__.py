"""Refinement of scored grasps with CasADi + IPOPT (docs/math.md): a constrained grasp optimisation of
the learned score from any method's best rows (:func:`~grasp_opt.refine.refinement.refine`), on the fixed-size
neighbourhood of a seed (:mod:`~grasp_opt.refine.neighbourhood`), the contact surface and finger spheres
(:mod:`~grasp_opt.refine.contact`) and the cached symbolic problem (:mod:`~grasp_opt.refine.problem`).
The methods that end with it, ``paper_refined``, ``geometric_refined`` and the control ``geometric_random_step``,
are in :mod:`~grasp_opt.refine.methods` and registered here.

Contract: refine sits above :mod:`grasp_opt.methods` (it takes any method's :class:`~grasp_opt.methods.ScoredGrasps`)
and below the planner; it depends on :mod:`grasp_opt.perception`, :mod:`grasp_opt.score` and the methods only.
"""

from grasp_opt.methods.registry import register_method
from grasp_opt.refine.contact import ContactSphere, ContactSurface, contact_spheres
from grasp_opt.refine.methods import RandomStepGeometric, RefinedGeometric, RefinedMethod, RefinedSampling
from grasp_opt.refine.neighbourhood import Neighbourhood, NeighbourhoodSizes
from grasp_opt.refine.problem import (
    CONVERGED_STATUSES,
    LinkSphere,
    RefinementProblem,
    RefineOptions,
    RefineOutcome,
    SeedSetup,
    link_spheres,
    refinement_problem,
    smooth_feature_function,
)
from grasp_opt.refine.refinement import RefineConfig, SolveReport, refine

__all__ = [
    "CONVERGED_STATUSES",
    "ContactSphere",
    "ContactSurface",
    "LinkSphere",
    "RandomStepGeometric",
    "Neighbourhood",
    "NeighbourhoodSizes",
    "RefineConfig",
    "RefineOptions",
    "RefineOutcome",
    "RefinedGeometric",
    "RefinedMethod",
    "RefinedSampling",
    "RefinementProblem",
    "SeedSetup",
    "SolveReport",
    "contact_spheres",
    "link_spheres",
    "refine",
    "refinement_problem",
    "smooth_feature_function",
]

for _method in (RefinedSampling, RefinedGeometric, RandomStepGeometric):  # listed after the methods they end
    register_method(_method)
