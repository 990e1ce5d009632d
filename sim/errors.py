"""The sim package's exceptions: one base class; and the install that brings the simulator."""

from __future__ import annotations

import importlib


class SimError(Exception):
    """Base class of every error raised by :mod:`sim`."""


class ObjectError(SimError, ValueError):
    """A bad object request: unknown class, bad size class, or a user mesh that cannot be used."""


class SceneError(SimError, ValueError):
    """A bad scene request (unknown kind, impossible placement)."""


#: The install that brings the simulator's packages (pyproject.toml's ``sim`` extra).
SIM_INSTALL_HINT = 'pip install "grasp-opt[sim]"'


class SimulatorNotInstalledError(SimError, ImportError):
    """A package of the simulator (the ``sim`` extra: mujoco, mink, daqp, trimesh, coacd) is not installed."""

    def __init__(self, module: str, what: str = "the simulator"):
        super().__init__(f"{what} needs the Python package {module!r}, which is not installed: {SIM_INSTALL_HINT}")
        self.module = module


def import_sim_package(name: str, what: str = "the simulator"):
    """``import name`` (a package of the sim extra), or :class:`SimulatorNotInstalledError` where it is not
    installed; ``what`` names what needs it in the message."""
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name != name:
            raise
        raise SimulatorNotInstalledError(name, what) from exc
