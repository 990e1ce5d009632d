"""The family of grasp methods, chosen by name (:func:`get_method`; :func:`method_names` lists them).

One file per method: :mod:`~grasp_opt.methods.paper_sampling` (``paper``), :mod:`~grasp_opt.methods.image_only`
(``image_only``), :mod:`~grasp_opt.methods.refinement` (``paper_refined``, ``geometric_refined``),
:mod:`~grasp_opt.methods.geometric` (``geometric``). A new method derives from
:class:`GraspMethod` and registers with :func:`register_method`.
"""

from grasp_opt.methods.base import GraspMethod, ScoredGrasps, Workspace
from grasp_opt.methods.geometric import GeometricGrasps
from grasp_opt.methods.image_only import ImageOnly
from grasp_opt.methods.paper_sampling import PaperSampling
from grasp_opt.methods.refinement import RefinedGeometric, RefinedMethod, RefinedSampling
from grasp_opt.methods.registry import get_method, method_names, register_method

# the built-in methods, in the order they are listed
for _method in (PaperSampling, ImageOnly, RefinedSampling, GeometricGrasps, RefinedGeometric):
    register_method(_method)

__all__ = [
    "GeometricGrasps",
    "GraspMethod",
    "ImageOnly",
    "PaperSampling",
    "RefinedGeometric",
    "RefinedMethod",
    "RefinedSampling",
    "ScoredGrasps",
    "Workspace",
    "get_method",
    "method_names",
    "register_method",
]
