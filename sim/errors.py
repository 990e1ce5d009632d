"""The sim package's exceptions: one base class."""

from __future__ import annotations


class SimError(Exception):
    """Base class of every error raised by :mod:`sim`."""


class ObjectError(SimError, ValueError):
    """A bad object request: unknown class, bad size class, or a user mesh that cannot be used."""


class SceneError(SimError, ValueError):
    """A bad scene request (unknown kind, impossible placement)."""
