"""Cloud clean-up for collision checks.

A time-of-flight sensor's noise (sigma 2 cm along the ray for the paper's SwissRanger) puts stray points a
few centimetres in front of every surface; an octree of them would keep the fingers from ever coming near
it. :func:`collision_cloud` therefore filters the depth: where the observation has its depth image, a 5x5
median over the valid pixels of the neighbourhood (about 5 times less noise on flat surfaces, edges kept);
for a bare point array, the mean of each point's 16 nearest neighbours. The features use the raw cloud;
only collision checking uses the filtered one.

:func:`support_height` finds the surface the objects stand on: the dominant horizontal plane (z up in the
world frame), from a histogram of point heights.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from grasp_opt.observation import Observation, backproject

__all__ = ["collision_cloud", "median_depth", "smooth", "support_height"]


def smooth(points: np.ndarray, k: int = 16) -> np.ndarray:
    """Mean of each point's ``k`` nearest neighbours (itself included), ``(N, 3)``."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) <= k:
        return points.copy()
    _, idx = cKDTree(points).query(points, k=k)
    return points[idx].mean(axis=1)


def median_depth(depth: np.ndarray, size: int = 5) -> np.ndarray:
    """Median of the valid (> 0) depths in each ``size`` x ``size`` window; 0 where the pixel was a hole."""
    valid = depth > 0
    filled = np.where(valid, depth, np.nan)
    out = ndimage.generic_filter(filled, np.nanmedian, size=size, mode="nearest")
    return np.where(valid & np.isfinite(out), out, 0.0)


def collision_cloud(obs: Observation) -> np.ndarray:
    """The observation's points, denoised for collision checking (see the module docstring)."""
    if obs.depth is None or obs.K is None or obs.pixel_index is None:
        return smooth(obs.points)
    d = _fast_median(obs.depth)
    pts = backproject(d, obs.K)[obs.pixel_index]
    T = obs.transform_camera_to_world
    ok = pts[:, 2] > 0
    return pts[ok] @ T[:3, :3].T + T[:3, 3]


def _fast_median(depth: np.ndarray, size: int = 5) -> np.ndarray:
    """:func:`median_depth` through a stack of shifted images (vectorised; same result)."""
    h, w = depth.shape
    r = size // 2
    padded = np.pad(np.where(depth > 0, depth, np.nan), r, mode="edge")
    stack = np.stack([padded[i : i + h, j : j + w] for i in range(size) for j in range(size)])
    with np.errstate(all="ignore"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            med = np.nanmedian(stack, axis=0)
    return np.where((depth > 0) & np.isfinite(med), med, 0.0)


def support_height(points: np.ndarray, bin_m: float = 0.005, min_fraction: float = 0.15) -> float | None:
    """Height (world z, m) of the dominant horizontal plane, or None when no height bin holds
    ``min_fraction`` of the points."""
    z = points[:, 2]
    if len(z) < 50:
        return None
    edges = np.arange(z.min(), z.max() + 2 * bin_m, bin_m)
    hist, edges = np.histogram(z, edges)
    k = int(np.argmax(hist))
    if hist[k] < min_fraction * len(z):
        return None
    return float((edges[k] + edges[k + 1]) / 2)
