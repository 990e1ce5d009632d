"""Compiled proximity tests of hand points against an object's points, for the section rule's checks.

Both loops read a :class:`Proximity`: a :class:`grasp_opt.perception.grid.Grid` of the object's points whose cell is at
least the distance tested, so a query point's neighbours lie in the 27 cells around it, and a dense map of the
cells that have a point among those 27 (a query in any other cell has no neighbour: one look-up) with each
cell's first point (a cell's points are found without a search);
a distance ``d`` counts when ``d < r`` (strictly, as ``scipy.spatial.cKDTree.query`` with
``distance_upper_bound=r``). The dense map is made where the grid has at most :data:`MAX_DENSE_CELLS` cells.

- :func:`any_within`: whether any query point ``(Q, 3)`` lies closer than ``r`` to a grid point (the
  approach sweep's clearance); it stops at the first.
- :func:`first_touch`: the first row, from ``j0`` on, of a closing table ``(rows, P, 3)`` (hand frame, moved
  to the world by ``R``, ``t``) with a point closer than ``r`` to the object: that row, the mean of the nearest
  object point of each touching finger point, and the mean of the touching finger points (world, m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.jit import compiled
from grasp_opt.perception.grid import Grid

__all__ = ["MAX_DENSE_CELLS", "Proximity", "any_within", "first_touch"]

MAX_DENSE_CELLS = 5_000_000  # cells of the dense maps at most (five bytes each)


@dataclass(frozen=True)
class Proximity:
    """The object's points as a :class:`Grid`, the dense map of cells with a point in their 27-neighbourhood and
    each cell key's first point (``dense`` False where the grid is too large for them: every query then
    searches the keys)."""

    grid: Grid
    near: np.ndarray  # (dims) bool, or (1, 1, 1) unused
    starts: np.ndarray  # (cells + 1,) int32: the points of cell key c are starts[c]:starts[c + 1]; or (1,) unused
    dense: bool

    @classmethod
    def build(cls, points: np.ndarray, cell: float) -> Proximity:
        grid = Grid.build(points, cell)
        dims = tuple(int(d) for d in grid.dims)
        if len(grid.points) == 0 or float(np.prod(np.asarray(dims, dtype=float))) > MAX_DENSE_CELLS:
            return cls(grid, np.zeros((1, 1, 1), dtype=np.bool_), np.zeros(1, dtype=np.int32), False)
        ijk = np.floor((grid.points - grid.origin) / grid.cell).astype(np.int64)
        occupied = np.zeros(dims, dtype=np.bool_)
        occupied[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = True
        near = occupied.copy()
        padded = np.pad(occupied, 1)
        for di in range(3):
            for dj in range(3):
                for dk in range(3):
                    near |= padded[di : di + dims[0], dj : dj + dims[1], dk : dk + dims[2]]
        starts = np.searchsorted(grid.keys, np.arange(int(np.prod(dims)) + 1), side="left").astype(np.int32)
        return cls(grid, near, starts, True)


def any_within(prox: Proximity, queries: np.ndarray, r: float) -> bool:
    """Whether any of ``queries`` ``(Q, 3)`` (world, m) is closer than ``r`` (m, at most the grid's cell) to a
    point of ``prox``."""
    grid = prox.grid
    if not 0 < r <= grid.cell:
        raise ValueError(f"any_within needs 0 < r ({r}) <= the grid's cell ({grid.cell})")
    if len(grid.points) == 0:
        return False
    q = np.ascontiguousarray(queries, dtype=np.float64).reshape(-1, 3)
    return bool(_any_within(grid.points, grid.keys, grid.origin, grid.dims, grid.cell, prox.near, prox.starts,
                            prox.dense, q, r * r))  # fmt: skip


def first_touch(
    prox: Proximity, table: np.ndarray, R: np.ndarray, t: np.ndarray, j0: int, r: float
) -> tuple[int, np.ndarray, np.ndarray]:
    """``(row, hit, finger)``: the first row ``>= j0`` of ``table`` ``(rows, P, 3)`` (hand frame; world =
    ``R @ p + t``) with a point closer than ``r`` to the grid's points, the mean of those points' nearest grid
    points and the mean of the touching points (world, m); row -1 (and NaNs) when no row touches."""
    grid = prox.grid
    if not 0 < r <= grid.cell:
        raise ValueError(f"first_touch needs 0 < r ({r}) <= the grid's cell ({grid.cell})")
    hit, finger = np.full(3, np.nan), np.full(3, np.nan)
    if len(grid.points) == 0:
        return -1, hit, finger
    table = np.ascontiguousarray(table, dtype=np.float64)
    R = np.ascontiguousarray(R, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.float64)
    row = _first_touch(grid.points, grid.keys, grid.origin, grid.dims, grid.cell, prox.near, prox.starts, prox.dense,
                       table, R, t, int(j0), r * r, hit, finger)  # fmt: skip
    return int(row), hit, finger


@compiled
def _nearest(points, keys, origin, dims, cell, near, starts, dense, x, y, z, r2):
    """Index of the grid point nearest ``(x, y, z)`` closer than ``sqrt(r2)`` (-1 for none)."""
    fi, fj, fk = np.floor((x - origin[0]) / cell), np.floor((y - origin[1]) / cell), np.floor((z - origin[2]) / cell)
    best, found = r2, -1
    if not (-2.0 < fi < dims[0] + 1.0 and -2.0 < fj < dims[1] + 1.0 and -2.0 < fk < dims[2] + 1.0):
        return found  # no cell of the grid among the 27 around it
    i0, j0, k0 = int(fi), int(fj), int(fk)
    if dense:
        if not (0 <= i0 < dims[0] and 0 <= j0 < dims[1] and 0 <= k0 < dims[2]) or not near[i0, j0, k0]:
            return found
    klo, khi = max(k0 - 1, 0), min(k0 + 1, dims[2] - 1)
    if klo > khi:
        return found
    for i in range(max(i0 - 1, 0), min(i0 + 2, dims[0])):
        for j in range(max(j0 - 1, 0), min(j0 + 2, dims[1])):
            base = (i * dims[1] + j) * dims[2]
            if dense:
                start, stop = starts[base + klo], starts[base + khi + 1]
            else:
                start = np.searchsorted(keys, base + klo, side="left")
                stop = np.searchsorted(keys, base + khi, side="right")
            for p in range(start, stop):
                dx, dy, dz = points[p, 0] - x, points[p, 1] - y, points[p, 2] - z
                d2 = dx * dx + dy * dy + dz * dz
                if d2 < best:
                    best, found = d2, p
    return found


@compiled
def _any_within(points, keys, origin, dims, cell, near, starts, dense, queries, r2):
    for q in range(queries.shape[0]):
        x, y, z = queries[q, 0], queries[q, 1], queries[q, 2]
        if _nearest(points, keys, origin, dims, cell, near, starts, dense, x, y, z, r2) >= 0:
            return True
    return False


@compiled
def _first_touch(points, keys, origin, dims, cell, near, starts, dense, table, R, t, j0, r2, hit, finger):
    for row in range(j0, table.shape[0]):
        n = 0
        hx = hy = hz = fx = fy = fz = 0.0
        for p in range(table.shape[1]):
            a, b, c = table[row, p, 0], table[row, p, 1], table[row, p, 2]
            x = R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0]
            y = R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1]
            z = R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2]
            k = _nearest(points, keys, origin, dims, cell, near, starts, dense, x, y, z, r2)
            if k >= 0:
                n += 1
                hx += points[k, 0]
                hy += points[k, 1]
                hz += points[k, 2]
                fx += x
                fy += y
                fz += z
        if n > 0:
            hit[0], hit[1], hit[2] = hx / n, hy / n, hz / n
            finger[0], finger[1], finger[2] = fx / n, fy / n, fz / n
            return row
    return -1
