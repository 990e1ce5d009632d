"""The kinematics package's exceptions: one base class, re-raised from backend errors with ``from``."""

from __future__ import annotations


class KinematicsError(Exception):
    """Base class of every error raised by :mod:`kinematics`."""


class RobotNotFoundError(KinematicsError, LookupError):
    """A robot name that is neither in the registry nor a folder on disk."""


class RobotModelError(KinematicsError, ValueError):
    """A robot folder whose model or hand metadata file is malformed; names the file and the field."""


class InputError(KinematicsError, ValueError):
    """An argument with the wrong shape or non-finite values; names the argument."""
