"""The one pass over the cloud that every feature family reads: per-configuration tallies, compiled.

For each of M hand configurations (centre c, rotation R with columns approach, closing, lateral; world
frame, m) and every cloud point q within ``radius`` of c, :func:`tally` adds up, in one loop compiled by
Numba:

- ``within[m, r]``: the points with ``|q - c| <= radii[r]`` (and ``<= radius``);
- ``codes[m, k]``: the points by code ``k = 9 enclosed + 3 side_lateral + side_approach`` (18 codes), where
  ``enclosed`` says whether the hand-frame offset ``R^T (q - c)`` lies in the box ``[box_lo, box_hi]`` (each
  axis inclusive) and each side is 0, 1, 2 for a hand-frame coordinate < 0, = 0, > 0;
- ``moments[m]``: over the points with ``|q - c| <= moment_radius``: the count, the sums of the offset
  ``q - c`` (x, y, z) and of its products (xx, xy, xz, yy, yz, zz): what a covariance needs.

The points within reach of a centre come from a :class:`grasp_opt.perception.grid.Grid` with cells of at least
``radius``, made once per cloud and radius (:meth:`grasp_opt.perception.cloud.CloudIndex.grid`). Configurations and
points are never paired in memory: the time is one distance test per point in the 27 cells around each
centre, and the memory ``O(M)``. The counts equal a brute-force count of the same tests (tests/test_features.py
compares them on real observations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.jit import compiled
from grasp_opt.perception.grid import Grid

__all__ = ["Tallies", "tally"]

N_CODES = 18
N_MOMENTS = 10  # count, sum x, y, z, sum xx, xy, xz, yy, yz, zz


@dataclass(frozen=True)
class Tallies:
    """What :func:`tally` returns for M configurations (see the module docstring)."""

    within: np.ndarray  # (M, R) int64
    codes: np.ndarray  # (M, 18) int64
    moments: np.ndarray  # (M, 10) float64


def tally(
    grid: Grid,
    centres: np.ndarray,
    rotations: np.ndarray,
    radius: float,
    radii: tuple[float, ...],
    moment_radius: float,
    box_lo: tuple[float, float, float],
    box_hi: tuple[float, float, float],
) -> Tallies:
    """The tallies of the points of ``grid`` within ``radius`` of each of the ``centres`` ``(M, 3)`` (world,
    m) for hand ``rotations`` ``(M, 3, 3)``; ``radius`` no larger than the grid's cell. Every tally counts
    among the points within ``radius`` only: a radius in ``radii`` beyond it counts those within ``radius``."""
    if not 0 < radius <= grid.cell:
        raise ValueError(f"tally needs 0 < radius ({radius}) <= the grid's cell ({grid.cell})")
    centres = np.ascontiguousarray(centres, dtype=np.float64).reshape(-1, 3)
    rotations = np.ascontiguousarray(rotations, dtype=np.float64).reshape(-1, 3, 3)
    M = len(centres)
    within = np.zeros((M, len(radii)), np.int64)
    codes = np.zeros((M, N_CODES), np.int64)
    moments = np.zeros((M, N_MOMENTS), np.float64)
    if M and len(grid.points):
        _tally_kernel(
            grid.points,
            grid.keys,
            grid.origin,
            grid.dims,
            grid.cell,
            centres,
            rotations,
            float(radius),
            np.asarray(radii, np.float64),
            float(moment_radius),
            np.asarray(box_lo, np.float64),
            np.asarray(box_hi, np.float64),
            within,
            codes,
            moments,
        )
    return Tallies(within, codes, moments)


@compiled
def _tally_kernel(
    points, keys, origin, dims, cell, centres, rotations, radius, radii, moment_radius, lo, hi, within, codes, moments
):
    r2 = radius * radius
    n_radii = radii.shape[0]
    radii2 = radii * radii
    moment_r2 = moment_radius * moment_radius
    for m in range(centres.shape[0]):
        cx, cy, cz = centres[m, 0], centres[m, 1], centres[m, 2]
        if not (np.isfinite(cx) and np.isfinite(cy) and np.isfinite(cz)):
            continue
        i0 = int(np.floor((cx - origin[0]) / cell))
        j0 = int(np.floor((cy - origin[1]) / cell))
        k0 = int(np.floor((cz - origin[2]) / cell))
        a0, a1, a2 = rotations[m, 0, 0], rotations[m, 1, 0], rotations[m, 2, 0]  # approach
        b0, b1, b2 = rotations[m, 0, 1], rotations[m, 1, 1], rotations[m, 2, 1]  # closing
        l0, l1, l2 = rotations[m, 0, 2], rotations[m, 1, 2], rotations[m, 2, 2]  # lateral
        n = sx = sy = sz = sxx = sxy = sxz = syy = syz = szz = 0.0
        klo, khi = max(k0 - 1, 0), min(k0 + 1, dims[2] - 1)
        if klo > khi:  # the centre's z cells lie outside the grid
            continue
        for i in range(max(i0 - 1, 0), min(i0 + 2, dims[0])):
            for j in range(max(j0 - 1, 0), min(j0 + 2, dims[1])):
                base = (i * dims[1] + j) * dims[2]
                start = np.searchsorted(keys, base + klo, side="left")
                stop = np.searchsorted(keys, base + khi, side="right")
                for p in range(start, stop):
                    dx, dy, dz = points[p, 0] - cx, points[p, 1] - cy, points[p, 2] - cz
                    d2 = dx * dx + dy * dy + dz * dz
                    if d2 > r2:
                        continue
                    # branch-free below: these tests are unpredictable, and a mispredicted branch costs more
                    # than the arithmetic it would skip
                    for r in range(n_radii):
                        within[m, r] += d2 <= radii2[r]
                    la = a0 * dx + a1 * dy + a2 * dz
                    lc = b0 * dx + b1 * dy + b2 * dz
                    ll = l0 * dx + l1 * dy + l2 * dz
                    enclosed = (
                        (lo[0] <= la) & (la <= hi[0]) & (lo[1] <= lc) & (lc <= hi[1]) & (lo[2] <= ll) & (ll <= hi[2])
                    )
                    code = 9 * enclosed + 3 * ((ll > 0) - (ll < 0) + 1) + (la > 0) - (la < 0) + 1
                    codes[m, code] += 1
                    w = 1.0 * (d2 <= moment_r2)
                    wx, wy, wz = w * dx, w * dy, w * dz
                    n += w
                    sx += wx
                    sy += wy
                    sz += wz
                    sxx += wx * dx
                    sxy += wx * dy
                    sxz += wx * dz
                    syy += wy * dy
                    syz += wy * dz
                    szz += wz * dz
        moments[m, 0], moments[m, 1], moments[m, 2], moments[m, 3] = n, sx, sy, sz
        moments[m, 4], moments[m, 5], moments[m, 6] = sxx, sxy, sxz
        moments[m, 7], moments[m, 8], moments[m, 9] = syy, syz, szz
