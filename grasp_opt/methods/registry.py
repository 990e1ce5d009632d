"""Grasp methods by name: :func:`register_method`, :func:`get_method`, :func:`method_names`."""

from __future__ import annotations

from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.family import GraspMethod
from grasp_opt.registry import Registry

__all__ = ["get_method", "method_names", "register_method"]

METHODS: Registry[GraspMethod] = Registry(GraspMethod, "grasp method", "known methods", PlannerInputError)

register_method = METHODS.register
method_names = METHODS.names
get_method = METHODS.get
