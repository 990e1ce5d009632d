"""The target's observed section across a hand rotation: what the sampler fits the fingers to (compiled).

For a hand rotation R (columns approach a, closing b, lateral l; world) at a candidate centre p (world, m),
a target point q has hand-frame coordinates ``u = a . (q - p)`` (depth along the approach), ``v = b . (q -
p)`` (across the closing axis) and ``w = l . (q - p)``. The section is the points with ``|w| < band_half``.
:func:`section_profile` bins it every ``depth_bin`` along u from its top and picks the contact depth below
the widest visible bin (see :mod:`grasp_opt.methods.sampler`); :func:`section_edges` gives the extent across the
closing axis of the section's points no deeper than a depth; :func:`opening_test` whether a pre-shape's
fingertips squeeze against each other and bracket it. Both are one pass in Numba: the sampler calls
them for every pre-shape it draws (thousands per plan), where NumPy's per-call overhead dominated.
"""

from __future__ import annotations

import numpy as np

from grasp_opt.jit import compiled

__all__ = ["OPENING_NARROW", "OPENING_NOT_OPPOSED", "OPENING_OK", "opening_test", "section_edges", "section_profile"]

OPENING_OK, OPENING_NOT_OPPOSED, OPENING_NARROW = 0, 1, 2


@compiled
def section_profile(pool, p, R, band_half, depth_bin, widest_fraction, max_contact_fraction):
    """``(u, v, top, contact)`` of the section of ``pool`` ``(N, 3)``: the band's depths and cross-closing
    coordinates (in pool order), its top (least u) and the contact depth before any jitter:
    ``max(min(top + (widest + 1) depth_bin, top + max_contact_fraction (far - top)), top + depth_bin / 2)``
    with ``widest`` the deepest bin whose width (extent of v) is at least ``widest_fraction`` of the largest.
    ``top`` and ``contact`` are NaN when the band holds fewer than 3 points."""
    n = pool.shape[0]
    u = np.empty(n)
    v = np.empty(n)
    k = 0
    for i in range(n):
        dx, dy, dz = pool[i, 0] - p[0], pool[i, 1] - p[1], pool[i, 2] - p[2]
        w = dx * R[0, 2] + dy * R[1, 2] + dz * R[2, 2]
        if abs(w) < band_half:
            u[k] = dx * R[0, 0] + dy * R[1, 0] + dz * R[2, 0]
            v[k] = dx * R[0, 1] + dy * R[1, 1] + dz * R[2, 1]
            k += 1
    u, v = u[:k], v[:k]
    if k < 3:
        return u, v, np.nan, np.nan
    top, far = u.min(), u.max()
    n_bins = int((far - top) / depth_bin) + 1
    hi = np.full(n_bins, -np.inf)
    lo = np.full(n_bins, np.inf)
    for i in range(k):
        b = min(int((u[i] - top) / depth_bin), n_bins - 1)
        hi[b] = max(hi[b], v[i])
        lo[b] = min(lo[b], v[i])
    widest_width = 0.0
    for b in range(n_bins):
        if hi[b] >= lo[b]:
            widest_width = max(widest_width, hi[b] - lo[b])
    widest = 0
    for b in range(n_bins):
        width = hi[b] - lo[b] if hi[b] >= lo[b] else 0.0
        if width >= widest_fraction * widest_width:
            widest = b
    contact = min(top + (widest + 1.0) * depth_bin, top + max_contact_fraction * (far - top))
    return u, v, top, max(contact, top + 0.5 * depth_bin)


@compiled
def section_edges(u, v, reach):
    """``(mean, min, max)`` of ``v`` over the points with ``u <= reach``; NaN when there are none."""
    total, lo, hi, n = 0.0, np.inf, -np.inf, 0
    for i in range(u.shape[0]):
        if u[i] <= reach:
            total += v[i]
            lo = min(lo, v[i])
            hi = max(hi, v[i])
            n += 1
    if n == 0:
        return np.nan, np.nan, np.nan
    return total / n, lo, hi


@compiled
def opening_test(ends, lo, hi, margin, cos_tol):
    """The pre-shape test of the sampler on fingertip positions ``ends`` ``(2, K, 3)`` (hand frame: rows open
    and closed): :data:`OPENING_NOT_OPPOSED` when a fingertip whose closing motion across the approach (y, z)
    exceeds 1 mm leaves the closing axis (y) by more than ``arccos(cos_tol)``; else :data:`OPENING_NARROW`
    when the open fingertips do not bracket ``[lo - margin, hi + margin]`` across the closing axis; else
    :data:`OPENING_OK`."""
    K = ends.shape[1]
    for j in range(K):
        my, mz = ends[1, j, 1] - ends[0, j, 1], ends[1, j, 2] - ends[0, j, 2]
        norm = np.sqrt(my * my + mz * mz)
        if norm > 1e-3 and abs(my) < cos_tol * norm:
            return OPENING_NOT_OPPOSED
    y_min, y_max = np.inf, -np.inf
    for j in range(K):
        y_min = min(y_min, ends[0, j, 1])
        y_max = max(y_max, ends[0, j, 1])
    if y_min > lo - margin or y_max < hi + margin:
        return OPENING_NARROW
    return OPENING_OK
