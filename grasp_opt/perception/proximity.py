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
- :func:`sweep_blocked`: whether hand points ``(Q, 3)`` (hand frame), moved by ``R``, ``t`` and back along
  the approach by each of a few shifts, come below a height or closer than ``r`` to the object (the approach
  sweep of the section rule).
- :func:`any_below`: whether a table's points of some rows lie below a height (world).

Given the :class:`grasp_opt.perception.point_groups.PointGroups` of the hand points, the loops skip every group whose
bounding sphere cannot reach the object: :class:`Proximity` also holds a lower bound on the distance from any
place to the object's points (a coarse map of the chessboard distance, in cells of :data:`BOUND_CELL`, to the
cells holding a point; beyond it the distance to the points' bounding box). The points of the other groups
are tested as without the groups, so the answers (and the means, summed in the points' order) are the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.jit import compiled
from grasp_opt.perception.grid import Grid
from grasp_opt.perception.point_groups import PointGroups

__all__ = ["BOUND_CELL", "MAX_DENSE_CELLS", "Proximity", "any_below", "any_within", "first_touch", "sweep_blocked"]

MAX_DENSE_CELLS = 5_000_000  # cells of the dense maps at most (five bytes each)
BOUND_CELL = 0.006  # m: cells of the distance bound map
BOUND_MARGIN = 3  # cells of the bound map around the points' bounding box
SLACK = 1e-9  # m taken off every distance bound (rounding of the moved points and of their cells)


@dataclass(frozen=True)
class Proximity:
    """The object's points as a :class:`Grid`, the dense map of cells with a point in their 27-neighbourhood and
    each cell key's first point (``dense`` False where the grid is too large for them: every query then
    searches the keys)."""

    grid: Grid
    near: np.ndarray  # (dims) bool, or (1, 1, 1) unused
    starts: np.ndarray  # (cells + 1,) int32: the points of cell key c are starts[c]:starts[c + 1]; or (1,) unused
    dense: bool
    bound: np.ndarray  # (bound dims) int32: chessboard distance (cells) to a cell with a point; (1, 1, 1) unused
    bound_origin: np.ndarray  # (3,) the lower corner of the bound map's cell (0, 0, 0)
    box: np.ndarray  # (2, 3): the points' bounding box, lower and upper corner (world, m)
    has_bound: bool

    @classmethod
    def build(cls, points: np.ndarray, cell: float) -> Proximity:
        grid = Grid.build(points, cell)
        dims = tuple(int(d) for d in grid.dims)
        bound, bound_origin, box, has_bound = _bound_map(grid.points)
        extra = (bound, bound_origin, box, has_bound)
        if len(grid.points) == 0 or float(np.prod(np.asarray(dims, dtype=float))) > MAX_DENSE_CELLS:
            return cls(grid, np.zeros((1, 1, 1), dtype=np.bool_), np.zeros(1, dtype=np.int32), False, *extra)
        ijk = np.floor((grid.points - grid.origin) / grid.cell).astype(np.int64)
        near = _near_map(ijk, np.asarray(dims, dtype=np.int64))
        counts = np.bincount(grid.keys, minlength=int(np.prod(dims)))  # starts[c]: how many keys lie below c
        starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
        return cls(grid, near, starts, True, *extra)

    def _args(self) -> tuple:
        g = self.grid
        return (
            g.points,
            g.keys,
            g.origin,
            g.dims,
            g.cell,
            self.near,
            self.starts,
            self.dense,
            self.bound,
            self.bound_origin,
            self.box,
            self.has_bound,
        )


def _bound_map(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """The chessboard distance map of ``points`` (cells of :data:`BOUND_CELL`, :data:`BOUND_MARGIN` cells around
    their box), its origin, their bounding box, and whether the map was made (not for no points or a map of
    more than :data:`MAX_DENSE_CELLS` cells)."""
    unused = np.zeros((1, 1, 1), dtype=np.int32)
    if len(points) == 0:
        return unused, np.zeros(3), np.zeros((2, 3)), False
    box = np.stack([points.min(axis=0), points.max(axis=0)])
    origin = box[0] - BOUND_MARGIN * BOUND_CELL
    dims = np.floor((box[1] - origin) / BOUND_CELL).astype(np.int64) + BOUND_MARGIN + 1
    if float(np.prod(dims.astype(float))) > MAX_DENSE_CELLS:
        return unused, origin, box, False
    ijk = np.floor((points - origin) / BOUND_CELL).astype(np.int64)
    occupied = np.zeros(tuple(int(d) for d in dims), dtype=np.bool_)
    occupied[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = True
    return _chessboard(occupied), origin, box, True


@compiled
def _near_map(ijk, dims):
    """The cells ``(dims)`` with a point's cell ``ijk`` ``(N, 3)`` among their 27 (bool)."""
    near = np.zeros((dims[0], dims[1], dims[2]), dtype=np.bool_)
    for p in range(ijk.shape[0]):
        i, j, k = ijk[p, 0], ijk[p, 1], ijk[p, 2]
        for a in range(max(i - 1, 0), min(i + 2, dims[0])):
            for b in range(max(j - 1, 0), min(j + 2, dims[1])):
                for c in range(max(k - 1, 0), min(k + 2, dims[2])):
                    near[a, b, c] = True
    return near


@compiled
def _chessboard(occupied):
    """Chessboard distance (cells, int32) of every cell to the nearest occupied one (a breadth-first search over
    the 26 neighbours)."""
    ni, nj, nk = occupied.shape
    far = ni + nj + nk
    out = np.full((ni, nj, nk), far, dtype=np.int32)
    queue = np.empty(ni * nj * nk, dtype=np.int64)
    tail = 0
    for i in range(ni):
        for j in range(nj):
            for k in range(nk):
                if occupied[i, j, k]:
                    out[i, j, k] = 0
                    queue[tail] = (i * nj + j) * nk + k
                    tail += 1
    head = 0
    while head < tail:
        c = queue[head]
        head += 1
        i, rest = c // (nj * nk), c % (nj * nk)
        j, k = rest // nk, rest % nk
        d = out[i, j, k] + 1
        for a in range(max(i - 1, 0), min(i + 2, ni)):
            for b in range(max(j - 1, 0), min(j + 2, nj)):
                for e in range(max(k - 1, 0), min(k + 2, nk)):
                    if out[a, b, e] > d:
                        out[a, b, e] = d
                        queue[tail] = (a * nj + b) * nk + e
                        tail += 1
    return out


def any_within(prox: Proximity, queries: np.ndarray, r: float) -> bool:
    """Whether any of ``queries`` ``(Q, 3)`` (world, m) is closer than ``r`` (m, at most the grid's cell) to a
    point of ``prox``."""
    grid = prox.grid
    if not 0 < r <= grid.cell:
        raise ValueError(f"any_within needs 0 < r ({r}) <= the grid's cell ({grid.cell})")
    if len(grid.points) == 0:
        return False
    q = np.ascontiguousarray(queries, dtype=np.float64).reshape(-1, 3)
    return bool(
        _any_within(
            grid.points, grid.keys, grid.origin, grid.dims, grid.cell, prox.near, prox.starts, prox.dense, q, r * r
        )
    )


def first_touch(
    prox: Proximity,
    table: np.ndarray,
    R: np.ndarray,
    t: np.ndarray,
    j0: int,
    r: float,
    groups: PointGroups | None = None,
) -> tuple[int, np.ndarray, np.ndarray]:
    """``(row, hit, finger)``: the first row ``>= j0`` of ``table`` ``(rows, P, 3)`` (hand frame; world =
    ``R @ p + t``) with a point closer than ``r`` to the grid's points, the mean of those points' nearest grid
    points and the mean of the touching points (world, m); row -1 (and NaNs) when no row touches. ``groups``:
    the table's :class:`PointGroups` (the same answer, faster)."""
    grid = prox.grid
    if not 0 < r <= grid.cell:
        raise ValueError(f"first_touch needs 0 < r ({r}) <= the grid's cell ({grid.cell})")
    hit, finger = np.full(3, np.nan), np.full(3, np.nan)
    if len(grid.points) == 0:
        return -1, hit, finger
    table = np.ascontiguousarray(table, dtype=np.float64)
    R = np.ascontiguousarray(R, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.float64)
    if groups is None:
        row = _first_touch(
            grid.points,
            grid.keys,
            grid.origin,
            grid.dims,
            grid.cell,
            prox.near,
            prox.starts,
            prox.dense,
            table,
            R,
            t,
            int(j0),
            r * r,
            hit,
            finger,
        )
    else:
        row = _first_touch_grouped(
            *prox._args(),
            table,
            groups.order,
            groups.starts,
            groups.centres,
            groups.radii,
            groups.travel,
            R,
            t,
            int(j0),
            r,
            hit,
            finger,
        )
    return int(row), hit, finger


def sweep_blocked(
    prox: Proximity,
    points: np.ndarray,
    groups: PointGroups,
    R: np.ndarray,
    t: np.ndarray,
    shifts: np.ndarray,
    r: float,
    z_min: float,
) -> bool:
    """Whether any of the hand points ``(Q, 3)`` (hand frame; ``groups`` their :class:`PointGroups`, one row),
    at ``R @ p + t - s * R[:, 0]`` for any shift ``s`` of ``shifts`` (m, back along the approach), lies
    below the height ``z_min`` (world, m) or closer than ``r`` (m, at most the grid's cell) to a point of
    ``prox``."""
    grid = prox.grid
    if not 0 < r <= grid.cell:
        raise ValueError(f"sweep_blocked needs 0 < r ({r}) <= the grid's cell ({grid.cell})")
    points = np.ascontiguousarray(points, dtype=np.float64)
    R = np.ascontiguousarray(R, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.float64)
    shifts = np.ascontiguousarray(shifts, dtype=np.float64)
    return bool(
        _sweep_blocked(
            *prox._args(),
            points,
            groups.order,
            groups.starts,
            groups.centres[0],
            groups.radii[0],
            R,
            t,
            shifts,
            r,
            float(z_min),
        )
    )


def any_below(table: np.ndarray, groups: PointGroups, R: np.ndarray, t: np.ndarray, j0: int, j1: int, z: float) -> bool:
    """Whether any point of rows ``j0`` to ``j1 - 1`` of ``table`` ``(rows, P, 3)`` (hand frame; ``groups`` its
    :class:`PointGroups`) lies below the height ``z`` (world, m) at ``R @ p + t``."""
    table = np.ascontiguousarray(table, dtype=np.float64)
    R = np.ascontiguousarray(R, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.float64)
    return bool(
        _any_below(table, groups.order, groups.starts, groups.centres, groups.radii, R, t, int(j0), int(j1), float(z))
    )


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
    # only the cells the ball of radius sqrt(r2) (and a slack) overlaps, of the 27 around (x, y, z)
    r = np.sqrt(r2) + SLACK
    ilo = max(i0 - 1, int(np.floor((x - r - origin[0]) / cell)), 0)
    ihi = min(i0 + 1, int(np.floor((x + r - origin[0]) / cell)), dims[0] - 1)
    jlo = max(j0 - 1, int(np.floor((y - r - origin[1]) / cell)), 0)
    jhi = min(j0 + 1, int(np.floor((y + r - origin[1]) / cell)), dims[1] - 1)
    klo = max(k0 - 1, int(np.floor((z - r - origin[2]) / cell)), 0)
    khi = min(k0 + 1, int(np.floor((z + r - origin[2]) / cell)), dims[2] - 1)
    if klo > khi:
        return found
    for i in range(ilo, ihi + 1):
        for j in range(jlo, jhi + 1):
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


@compiled
def _lower_bound(bound, bound_origin, box, has_bound, x, y, z):
    """A lower bound (m) on the distance from ``(x, y, z)`` to the points: the distance to their box, and where
    the bound map covers the place, (chessboard cells - 1) x the cell."""
    dx = max(box[0, 0] - x, x - box[1, 0], 0.0)
    dy = max(box[0, 1] - y, y - box[1, 1], 0.0)
    dz = max(box[0, 2] - z, z - box[1, 2], 0.0)
    out = np.sqrt(dx * dx + dy * dy + dz * dz)
    if has_bound:
        fi = np.floor((x - bound_origin[0]) / BOUND_CELL)
        fj = np.floor((y - bound_origin[1]) / BOUND_CELL)
        fk = np.floor((z - bound_origin[2]) / BOUND_CELL)
        ni, nj, nk = bound.shape
        if 0.0 <= fi < ni and 0.0 <= fj < nj and 0.0 <= fk < nk:
            out = max(out, (bound[int(fi), int(fj), int(fk)] - 1.0) * BOUND_CELL)
    return out - SLACK


@compiled
def _first_touch_grouped(
    points,
    keys,
    origin,
    dims,
    cell,
    near,
    starts,
    dense,
    bound,
    bound_origin,
    box,
    has_bound,
    table,
    order,
    gstarts,
    centres,
    radii,
    travel,
    R,
    t,
    j0,
    r,
    hit,
    finger,
):
    r2 = r * r
    rows, n_points, n_groups = table.shape[0], table.shape[1], gstarts.shape[0] - 1
    touch = np.full(n_points, -1, dtype=np.int64)
    next_row = np.full(n_groups, j0, dtype=np.int64)  # a group cannot touch before this row
    for row in range(j0, rows):
        n = 0
        for g in range(n_groups):
            if row < next_row[g]:
                continue
            a, b, c = centres[row, g, 0], centres[row, g, 1], centres[row, g, 2]
            x = R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0]
            y = R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1]
            z = R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2]
            slack = _lower_bound(bound, bound_origin, box, has_bound, x, y, z) - radii[row, g] - r
            if slack >= 0.0:  # every point of the group is at least r + slack away until it travels slack
                limit = travel[row, g] + slack
                nxt = row + 1
                while nxt < rows and travel[nxt, g] < limit:
                    nxt += 1
                next_row[g] = nxt
                continue
            for q in range(gstarts[g], gstarts[g + 1]):
                p = order[q]
                a, b, c = table[row, p, 0], table[row, p, 1], table[row, p, 2]
                x = R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0]
                y = R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1]
                z = R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2]
                k = _nearest(points, keys, origin, dims, cell, near, starts, dense, x, y, z, r2)
                if k >= 0:
                    touch[p] = k
                    n += 1
        if n > 0:  # the means in the points' order, as without the groups
            hx = hy = hz = fx = fy = fz = 0.0
            for p in range(n_points):
                k = touch[p]
                if k < 0:
                    continue
                a, b, c = table[row, p, 0], table[row, p, 1], table[row, p, 2]
                hx += points[k, 0]
                hy += points[k, 1]
                hz += points[k, 2]
                fx += R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0]
                fy += R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1]
                fz += R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2]
            hit[0], hit[1], hit[2] = hx / n, hy / n, hz / n
            finger[0], finger[1], finger[2] = fx / n, fy / n, fz / n
            return row
    return -1


@compiled
def _sweep_blocked(
    points,
    keys,
    origin,
    dims,
    cell,
    near,
    starts,
    dense,
    bound,
    bound_origin,
    box,
    has_bound,
    hand,
    order,
    gstarts,
    centres,
    radii,
    R,
    t,
    shifts,
    r,
    z_min,
):
    r2 = r * r
    n_groups = gstarts.shape[0] - 1
    next_shift = np.zeros(n_groups, dtype=np.int64)  # a group cannot be in the way before this shift
    for s in range(shifts.shape[0]):
        sx, sy, sz = shifts[s] * R[0, 0], shifts[s] * R[1, 0], shifts[s] * R[2, 0]
        for g in range(n_groups):
            if s < next_shift[g]:
                continue
            a, b, c = centres[g, 0], centres[g, 1], centres[g, 2]
            x = R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0] - sx
            y = R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1] - sy
            z = R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2] - sz
            high = z - radii[g] - SLACK - z_min  # how far the group's lowest point can be above z_min
            slack = min(high, _lower_bound(bound, bound_origin, box, has_bound, x, y, z) - radii[g] - r)
            if slack >= 0.0:  # the hand moves by |shift difference| (the approach is a unit vector)
                nxt = s + 1
                while nxt < shifts.shape[0] and abs(shifts[nxt] - shifts[s]) < slack - SLACK:
                    nxt += 1
                next_shift[g] = nxt
                continue
            for q in range(gstarts[g], gstarts[g + 1]):
                p = order[q]
                a, b, c = hand[p, 0], hand[p, 1], hand[p, 2]
                x = R[0, 0] * a + R[0, 1] * b + R[0, 2] * c + t[0] - sx
                y = R[1, 0] * a + R[1, 1] * b + R[1, 2] * c + t[1] - sy
                z = R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2] - sz
                if z < z_min:
                    return True
                if _nearest(points, keys, origin, dims, cell, near, starts, dense, x, y, z, r2) >= 0:
                    return True
    return False


@compiled
def _any_below(table, order, gstarts, centres, radii, R, t, j0, j1, z_min):
    for row in range(j0, j1):
        for g in range(gstarts.shape[0] - 1):
            a, b, c = centres[row, g, 0], centres[row, g, 1], centres[row, g, 2]
            if R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2] - radii[row, g] - SLACK >= z_min:
                continue
            for q in range(gstarts[g], gstarts[g + 1]):
                p = order[q]
                a, b, c = table[row, p, 0], table[row, p, 1], table[row, p, 2]
                if R[2, 0] * a + R[2, 1] * b + R[2, 2] * c + t[2] < z_min:
                    return True
    return False
