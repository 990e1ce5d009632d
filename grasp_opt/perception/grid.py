"""A cubic-cell grid over a point cloud for fixed-radius neighbour loops in compiled code.

Points are sorted by the key of their cell; a loop finds a cell's points by binary search on the keys, so
there is no dense array over the cloud's extent (a far outlier costs nothing) and the memory is ``O(N)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Grid"]


@dataclass(frozen=True)
class Grid:
    """Points ``(N, 3)`` (world, m) sorted by the key of their cubic cell of side ``cell`` (m).

    The key of integer cell ``(i, j, k)`` (from ``origin``) is ``(i * dims[1] + j) * dims[2] + k``, so the
    three cells along z at fixed ``(i, j)`` are one run of keys.
    """

    points: np.ndarray  # (N, 3) float64, sorted by key
    keys: np.ndarray  # (N,) int64, ascending
    origin: np.ndarray  # (3,) the lower corner of cell (0, 0, 0)
    dims: np.ndarray  # (3,) int64 cells per axis
    cell: float

    @classmethod
    def build(cls, points: np.ndarray, cell: float) -> Grid:
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        if not cell > 0:
            raise ValueError(f"Grid cell must be positive; got {cell}")
        if len(points) == 0:
            return cls(points, np.zeros(0, np.int64), np.zeros(3), np.ones(3, np.int64), float(cell))
        origin = points.min(axis=0) - cell  # a margin of one cell: a centre's neighbours never index below 0
        ijk = np.floor((points - origin) / cell).astype(np.int64)
        dims = ijk.max(axis=0) + 2
        if float(np.prod(dims.astype(float))) >= 2.0**62:
            extent = points.max(axis=0) - points.min(axis=0)
            raise ValueError(
                f"Grid: the points span {extent.round(1).tolist()} m, too far for cells of {cell} m (the cell keys "
                "would overflow); are the points in metres? Crop the cloud to the workspace"
            )
        keys = (ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]
        order = np.argsort(keys, kind="stable")
        return cls(np.ascontiguousarray(points[order]), keys[order], origin, dims, float(cell))
