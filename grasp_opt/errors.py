"""grasp_opt's exceptions: one base class; each error names the input at fault and the fix."""

from __future__ import annotations


class GraspOptError(Exception):
    """Base class of every error raised by :mod:`grasp_opt`."""


class ObservationError(GraspOptError, ValueError):
    """A point cloud, depth image, image, mask or camera pose that cannot be used as given."""


class ModelFileError(GraspOptError, ValueError):
    """A grasp-score or image-classifier model file that is malformed or of another feature version."""


class PlannerInputError(GraspOptError, ValueError):
    """A bad argument to the planner (budget, seed, method)."""


class DatasetError(GraspOptError, ValueError):
    """A labelled-grasp dataset folder or shard that cannot be read (missing, malformed, wrong split)."""


class TrainingDataError(GraspOptError, ValueError):
    """Labelled data too small or too unbalanced to fit a model from (the counts and the fix in the message)."""


class ImplausibleInputWarning(UserWarning):
    """An input that is valid but probably wrong (intrinsics whose field of view or support plane is implausibly
    wide); the message gives the numbers and what to check."""
