"""Cloud preparation: denoising (for clearance, candidates and features), the support plane, the spatial index.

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
from scipy.spatial import cKDTree

from grasp_opt.grid import Grid
from grasp_opt.observation import Observation, backproject

EDGE_JUMP_M = 0.05
VOXEL_M = 0.01
COARSE_VOXEL_M = 0.02
SUPPORT_BAND_M = 0.015

__all__ = [
    "CloudIndex",
    "PreparedCloud",
    "denoised_points",
    "median_depth",
    "prepare_cloud",
    "smooth",
    "support_height",
    "voxel_downsample",
]


def smooth(points: np.ndarray, k: int = 16) -> np.ndarray:
    """Mean of each point's ``k`` nearest neighbours (itself included), ``(N, 3)``."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) <= k:
        return points.copy()
    _, idx = cKDTree(points).query(points, k=k)
    return points[idx].mean(axis=1)


def denoised_points(obs: Observation, depth_median: np.ndarray | None = None) -> np.ndarray:
    """The observation's points denoised (see the module docstring), aligned with ``obs.points`` (same rows;
    a point whose window has no valid median keeps its raw position). ``depth_median``: ``median_depth`` of
    ``obs.depth`` where the caller has it already."""
    if obs.depth is None or obs.K is None or obs.pixel_index is None:
        return smooth(obs.points)
    d = median_depth(obs.depth) if depth_median is None else depth_median
    # at a silhouette the window's median can be the background: keep the raw depth where the median
    # moved the pixel by more than EDGE_JUMP_M
    d = np.where(np.abs(d - obs.depth) <= EDGE_JUMP_M, d, obs.depth)
    cam = backproject(d, obs.K)[obs.pixel_index]
    T = obs.transform_camera_to_world
    world = cam @ T[:3, :3].T + T[:3, 3]
    return np.where((cam[:, 2] > 0)[:, None], world, obs.points)


def voxel_downsample(points: np.ndarray, voxel: float = VOXEL_M) -> np.ndarray:
    """One point (the first) per occupied voxel of side ``voxel`` metres."""
    keys = np.floor(points / voxel).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return points[np.sort(first)]


class CloudIndex:
    """A cloud prepared for feature queries: fine and coarse voxel-reduced points, their KD-trees and, made on
    first use, their cell grids for the features' compiled tallies (:meth:`grid`).

    ``support_z`` (world z of the support surface, m; None when there is none) removes the support plane
    and everything within :data:`SUPPORT_BAND_M` above it from the counted points, as tabletop segmentation
    does, and anchors the height features. The fine cloud keeps one point per ``voxel`` (1 cm), the coarse
    one per ``coarse_voxel`` (2 cm): counts then measure surface area rather than sensor density (a
    SwissRanger at 1 m samples every ~5 mm; any denser sensor is reduced to the same density).
    """

    def __init__(
        self,
        points: np.ndarray,
        voxel: float = VOXEL_M,
        coarse_voxel: float = COARSE_VOXEL_M,
        support_z: float | None = None,
    ):
        points = np.asarray(points, dtype=np.float64)
        self.support_z = support_z
        if support_z is not None:
            above = points[:, 2] > support_z + SUPPORT_BAND_M
            if above.sum() >= 3:
                points = points[above]
        self.points = voxel_downsample(points, voxel)
        self.tree = cKDTree(self.points)
        self.coarse_points = voxel_downsample(self.points, coarse_voxel)
        self.coarse_tree = cKDTree(self.coarse_points)
        self._grids: dict[tuple[str, float], Grid] = {}

    def grid(self, which: str, cell: float) -> Grid:
        """The :class:`~grasp_opt.grid.Grid` of the ``"fine"`` or ``"coarse"`` points with cells of ``cell``
        (m), made on the first call and kept: features of every batch on this cloud share it."""
        key = (which, float(cell))
        if key not in self._grids:
            if which not in ("fine", "coarse"):
                raise ValueError(f"CloudIndex.grid: which must be 'fine' or 'coarse'; got {which!r}")
            self._grids[key] = Grid.build(self.points if which == "fine" else self.coarse_points, cell)
        return self._grids[key]


@dataclass
class PreparedCloud:
    """An observation prepared once and handed on to every stage of the planner (and to labelling):

    - ``observation``: what the sensor gave;
    - ``points``: the denoised points ``(N, 3)`` (world, m), row-aligned with ``observation.points``;
    - ``support_z``: the support surface's height (world z, m), None without a support plane;
    - ``index``: the feature index over the objects (support removed, voxel clouds, KD-trees);
    - ``target_points``: the denoised points of the target mask (all points without a mask);
    - ``depth_median``: :func:`median_depth` of the depth image (m; None without one), made once for the
      denoising and kept for the methods that read the image (``geometric``'s visibility mirror).
    """

    observation: Observation
    points: np.ndarray
    support_z: float | None
    index: CloudIndex
    depth_median: np.ndarray | None = None

    @classmethod
    def from_observation(cls, obs: Observation) -> PreparedCloud:
        """Denoise, find the support plane, index the rest for the features (the planner's and the
        dataset's one pipeline, so that models train on the features they are used with)."""
        median = None if obs.depth is None else median_depth(obs.depth)
        pts = denoised_points(obs, median)
        support = support_height(pts)
        return cls(obs, pts, support, CloudIndex(pts, support_z=support), median)

    @property
    def target_points(self) -> np.ndarray:
        mask = self.observation.point_mask
        return self.points if mask is None else self.points[mask]

    @property
    def camera_position(self) -> np.ndarray:
        return self.observation.camera_position


def prepare_cloud(obs: Observation) -> PreparedCloud:
    """:meth:`PreparedCloud.from_observation`."""
    return PreparedCloud.from_observation(obs)


def median_depth(depth: np.ndarray, size: int = 5) -> np.ndarray:
    """Median of the valid (> 0) depths in each ``size`` x ``size`` window (0 where the pixel was a hole),
    through a stack of shifted images (vectorised)."""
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
