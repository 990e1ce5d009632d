"""Refinement of scored grasps with CasADi + IPOPT (DESIGN.md section 5): a constrained grasp optimisation of
the learned score from any method's best rows (:func:`~grasp_opt.refine.refine.refine`), on the fixed-size
neighbourhood of a seed (:mod:`~grasp_opt.refine.neighbourhood`), the contact surface and finger spheres
(:mod:`~grasp_opt.refine.contact`) and the cached symbolic problem (:mod:`~grasp_opt.refine.problem`).
The methods that end with it are in :mod:`grasp_opt.methods.refinement`."""

from grasp_opt.refine.contact import ContactSphere, ContactSurface, contact_spheres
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
from grasp_opt.refine.refine import RefineConfig, SolveReport, refine

__all__ = [
    "CONVERGED_STATUSES",
    "ContactSphere",
    "ContactSurface",
    "LinkSphere",
    "Neighbourhood",
    "NeighbourhoodSizes",
    "RefineConfig",
    "RefineOptions",
    "RefineOutcome",
    "RefinementProblem",
    "SeedSetup",
    "SolveReport",
    "contact_spheres",
    "link_spheres",
    "refine",
    "refinement_problem",
    "smooth_feature_function",
]
