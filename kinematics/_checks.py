"""Argument validation shared by the kinematics package (wrong shapes, NaN/inf)."""

from __future__ import annotations

import numpy as np

from kinematics.errors import InputError


def as_finite_array(value, name: str, shape: tuple[int | None, ...]) -> np.ndarray:
    """Return ``value`` as a float64 array of ``shape`` (``None`` = any size), else raise InputError.

    The message names the argument, the shape expected and the one received, or where the NaN/inf is.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric with shape {_fmt(shape)}; got {type(value).__name__}") from exc
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape, strict=False)):
        raise InputError(f"{name} must have shape {_fmt(shape)}; got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))
        raise InputError(
            f"{name} contains {len(bad)} NaN/inf value(s), first at index {tuple(int(i) for i in bad[0])}; "
            "pass finite numbers"
        )
    return arr


def as_transform(value, name: str) -> np.ndarray:
    """Validate a 4x4 homogeneous transform (finite, rotation block orthonormal, last row 0 0 0 1)."""
    arr = as_finite_array(value, name, (4, 4))
    rot = arr[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0:
        raise InputError(f"{name} must be a rigid transform: its 3x3 rotation block is not a proper rotation")
    if not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0]):
        raise InputError(f"{name} must be homogeneous: last row must be [0, 0, 0, 1]; got {arr[3].tolist()}")
    return arr


def _fmt(shape: tuple[int | None, ...]) -> str:
    return "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
