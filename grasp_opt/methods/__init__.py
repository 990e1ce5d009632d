"""The family of grasp methods, chosen by name (:func:`get_method`; :func:`method_names` lists them).

One file per method: :mod:`~grasp_opt.methods.paper_sampling` (``paper``), :mod:`~grasp_opt.methods.image_only`
(``image_only``), :mod:`~grasp_opt.methods.geometric` (``geometric``, and ``geometric_side`` with the side family of
:mod:`~.side_grasps`); the methods that end with refinement
(``paper_refined``, ``geometric_refined``) are :mod:`grasp_opt.refine.methods`, registered by
:mod:`grasp_opt.refine`. A new method derives from :class:`GraspMethod` and registers with
:func:`register_method`.

Contract: a method gets the :class:`PlanContext` the planner builds from one observation and returns
:class:`ScoredGrasps` (IK-feasible, clear of the cloud, scored); it depends on :mod:`grasp_opt.perception`,
:mod:`grasp_opt.score`, never on refinement, the planner or the approach. Its shared parts:
the candidate hand centres (:mod:`~.candidates`), the paper's sampler (:mod:`~.sampler`), the section rule
(:mod:`~.section_profile`, :mod:`~.section_grasps`) and the clearance checker (:mod:`~.clearance`).
See docs/architecture.md.
"""

from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from grasp_opt.methods.geometric import GeometricGrasps, GeometricSide
from grasp_opt.methods.image_only import ImageOnly
from grasp_opt.methods.paper_sampling import PaperSampling
from grasp_opt.methods.registry import get_method, method_names, register_method

# the built-in methods, in the order they are listed
for _method in (PaperSampling, ImageOnly, GeometricGrasps, GeometricSide):
    register_method(_method)

__all__ = [
    "GeometricGrasps",
    "GeometricSide",
    "GraspMethod",
    "ImageOnly",
    "PaperSampling",
    "ScoredGrasps",
    "PlanContext",
    "get_method",
    "method_names",
    "register_method",
]
