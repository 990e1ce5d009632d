"""Cloud preparation: denoising (for clearance, candidates and features) and the support plane.

A time-of-flight sensor's noise (sigma 2 cm along the ray for the paper's SwissRanger) puts stray points a
few centimetres in front of every surface; an octree of them would keep the fingers from ever coming near
it, and would blur the features. :func:`denoised_points` therefore filters the depth: where the observation
has its depth image, a 5x5 median over the valid pixels of the neighbourhood (2 to 4 times less noise on
flat surfaces; a pixel the median would move by more than 5 cm, at a silhouette, keeps its raw depth);
for a bare point array, the mean of each point's 16 nearest neighbours. The
planner uses the denoised points for everything: candidates, features and clearance
(:func:`prepare_cloud`).

:func:`support_height` finds the surface the objects stand on: the dominant horizontal plane (z up in the
world frame), from a histogram of point heights.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from grasp_opt.features import CloudIndex
from grasp_opt.observation import Observation, backproject

EDGE_JUMP_M = 0.05

__all__ = [
    "PreparedCloud",
    "collision_cloud",
    "denoised_points",
    "median_depth",
    "prepare_cloud",
    "smooth",
    "support_height",
]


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


def denoised_points(obs: Observation) -> np.ndarray:
    """The observation's points denoised (see the module docstring), aligned with ``obs.points`` (same rows;
    a point whose window has no valid median keeps its raw position)."""
    if obs.depth is None or obs.K is None or obs.pixel_index is None:
        return smooth(obs.points)
    d = _fast_median(obs.depth)
    # at a silhouette the window's median can be the background: keep the raw depth where the median
    # moved the pixel by more than EDGE_JUMP_M
    d = np.where(np.abs(d - obs.depth) <= EDGE_JUMP_M, d, obs.depth)
    cam = backproject(d, obs.K)[obs.pixel_index]
    T = obs.transform_camera_to_world
    world = cam @ T[:3, :3].T + T[:3, 3]
    return np.where((cam[:, 2] > 0)[:, None], world, obs.points)


collision_cloud = denoised_points  # the name the planner's clearance check reads best with


@dataclass
class PreparedCloud:
    """What the planner computes from an observation once: denoised points (aligned with ``obs.points``),
    the support height (None without a support plane) and the feature index over the objects."""

    points: np.ndarray
    support_z: float | None
    index: CloudIndex


def prepare_cloud(obs: Observation) -> PreparedCloud:
    """Denoise, find the support plane, index the rest for the features (the planner's and the dataset's
    one pipeline, so that models train on the features they are used with)."""
    pts = denoised_points(obs)
    support = support_height(pts)
    return PreparedCloud(pts, support, CloudIndex(pts, support_z=support))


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


def support_height(points: np.ndarray, bin_m: float = 0.02, min_fraction: float = 0.15) -> float | None:
    """Height (world z, m) of the dominant horizontal plane, or None when no ``bin_m`` height bin holds
    ``min_fraction`` of the points: the median height of the points near the fullest bin, re-centred."""
    z = points[:, 2]
    if len(z) < 50:
        return None
    edges = np.arange(z.min(), z.max() + 2 * bin_m, bin_m)
    hist, edges = np.histogram(z, edges)
    k = int(np.argmax(hist))
    if hist[k] < min_fraction * len(z):
        return None
    est = (edges[k] + edges[k + 1]) / 2
    for _ in range(3):  # re-centre the window on the plane's median
        est = float(np.median(z[np.abs(z - est) <= 1.5 * bin_m]))
    return est
