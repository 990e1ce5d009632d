"""The hand frame's convention: columns approach (x), closing (y), lateral (z), in the world frame."""

from __future__ import annotations

import numpy as np

__all__ = ["RollsAbout", "hand_rotation"]


def hand_rotation(approach: np.ndarray, roll: float) -> np.ndarray:
    """Rotation ``(3, 3)`` whose columns are the unit ``approach`` axis, the closing axis and the lateral axis.

    ``roll`` (rad) turns the closing axis about the approach axis, from a reference closing axis
    perpendicular to the approach and to world z (to world x when the approach is within ~25 deg of z).
    """
    return RollsAbout(approach).at(roll)


class RollsAbout:
    """The hand rotations about one ``approach`` axis (:func:`hand_rotation` for every ``roll``), its reference
    axes computed once: a sampler that tries several rolls about the same approach pays for them once."""

    def __init__(self, approach: np.ndarray):
        a = np.asarray(approach, dtype=np.float64)
        ref = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        b0 = _cross(a, ref)
        b0 /= np.linalg.norm(b0)
        self.approach, self._b0, self._c0 = a, b0, _cross(a, b0)

    def at(self, roll: float) -> np.ndarray:
        """The rotation with the closing axis turned by ``roll`` (rad) from the reference."""
        a = self.approach
        b = np.cos(roll) * self._b0 + np.sin(roll) * self._c0
        out = np.empty((3, 3))
        out[:, 0], out[:, 1], out[:, 2] = a, b, _cross(a, b)
        return out


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``np.cross`` of two 3-vectors, the same arithmetic without its per-call overhead (the sampler builds
    thousands of frames per plan)."""
    return np.array([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])
