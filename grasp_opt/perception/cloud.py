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
world frame), from a histogram of point heights. :func:`check_scene` says when a prepared cloud gives the
planner nothing to grasp: no horizontal support plane (with the frame fix where the dominant plane is tilted:
a camera-frame cloud declared as the world's), or nothing standing on it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from grasp_opt.errors import ImplausibleInputWarning, ObservationError
from grasp_opt.jit import compiled
from grasp_opt.perception.grid import Grid
from grasp_opt.perception.observation import Observation, backproject

EDGE_JUMP_M = 0.05
VOXEL_M = 0.01
COARSE_VOXEL_M = 0.02
SUPPORT_BAND_M = 0.015
#: A support plane tilted more than this (degrees) from the world's horizontal is not one. A table seen from a
#: camera pitched down 30 to 60 degrees is tilted as much in the camera's frame: such a cloud is in the camera
#: frame, declared as the world's. Real tables and the simulated ones lie within 1 degree.
MAX_SUPPORT_TILT_DEG = 20.0
#: Something stands on the support when at least this many target points (all points without a mask) lie more
#: than :data:`SUPPORT_BAND_M` above it (the fewest of the ``geometric`` method; a 2 cm plate seen at 1 m
#: leaves hundreds).
MIN_TARGET_POINTS = 10
#: A support plane narrower than this (m, 2nd to 98th percentile, along either world axis) is an object's own flat
#: part in a cloud cropped to the object: a sensor that sees the table sees more of it (a 45-degree field of view
#: spans 0.33 m at 0.4 m; the simulated sensor sees 0.73 x 0.82 m of the table; the flat parts of the simulated
#: objects alone span 0.02 to 0.33 m).
MIN_SUPPORT_EXTENT_M = 0.2
#: A support plane wider than this (m, 2nd to 98th percentile) is a tabletop seen through wrong intrinsics (a
#: focal length too short spreads the points) or depth units: a warning with the numbers.
MAX_SUPPORT_WIDTH_M = 10.0

__all__ = [
    "CloudIndex",
    "PreparedCloud",
    "SceneProblem",
    "check_scene",
    "denoised_points",
    "dominant_plane",
    "masked_median_points",
    "median_depth",
    "prepare_cloud",
    "knn_mean",
    "support_height",
    "voxel_downsample",
]


def knn_mean(points: np.ndarray, k: int = 16) -> np.ndarray:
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
        return knn_mean(obs.points)
    d = median_depth(obs.depth) if depth_median is None else depth_median
    # at a silhouette the window's median can be the background: keep the raw depth where the median
    # moved the pixel by more than EDGE_JUMP_M
    d = np.where(np.abs(d - obs.depth) <= EDGE_JUMP_M, d, obs.depth)
    cam = backproject(d, obs.K)[obs.pixel_index]
    T = obs.transform_camera_to_world
    world = cam @ T[:3, :3].T + T[:3, 3]
    return np.where((cam[:, 2] > 0)[:, None], world, obs.points)


def voxel_downsample(points: np.ndarray, voxel: float = VOXEL_M) -> np.ndarray:
    """One point (the first) per occupied voxel of side ``voxel`` metres, in the points' order."""
    if len(points) == 0:
        return points
    keys = np.floor(points / voxel).astype(np.int64)
    keys -= keys.min(axis=0)
    span = keys.max(axis=0) + 1
    if float(np.prod(span.astype(float))) < 2.0**62:  # one integer per voxel: a 1-D unique, far faster than rows
        packed = (keys[:, 0] * span[1] + keys[:, 1]) * span[2] + keys[:, 2]
        _, first = np.unique(packed, return_index=True)
    else:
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
        """The :class:`~grasp_opt.perception.grid.Grid` of the ``"fine"`` or ``"coarse"`` points with cells of ``cell``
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
    """Median of the valid (> 0) depths in each ``size`` x ``size`` window (0 where the pixel was a hole), the
    image's edge pixels repeated beyond it (compiled: each window's valid depths sorted; of an even count, the mean
    of the two middle ones, as ``numpy.nanmedian``; in the dtype ``numpy.where(depth > 0, depth, nan)`` has)."""
    valid = np.where(depth > 0, depth, np.nan)
    if not np.isfinite(valid[depth > 0]).all():  # an infinite depth: numpy's own ordering of it
        return _median_depth_numpy(depth, size)
    return _median_depth(np.ascontiguousarray(valid), size // 2)


@compiled
def _median_depth(valid, r):
    h, w = valid.shape
    out = np.zeros_like(valid)
    buf = np.empty((2 * r + 1) ** 2, dtype=valid.dtype)
    for i in range(h):
        for j in range(w):
            if np.isnan(valid[i, j]):
                continue  # a hole stays 0
            n = 0
            for a in range(i - r, i + r + 1):
                ia = min(max(a, 0), h - 1)
                for b in range(j - r, j + r + 1):
                    v = valid[ia, min(max(b, 0), w - 1)]
                    if not np.isnan(v):  # insertion into the sorted buffer
                        k = n
                        while k > 0 and buf[k - 1] > v:
                            buf[k] = buf[k - 1]
                            k -= 1
                        buf[k] = v
                        n += 1
            lo, hi = buf[(n - 1) // 2], buf[n // 2]
            out[i, j] = (lo + hi) / 2  # the middle one twice for an odd count (exact)
    return out


def masked_median_points(obs: Observation, size: int = 9) -> np.ndarray | None:
    """The target mask's points ``(M, 3)`` (world, m; row-aligned with ``obs.points[obs.point_mask]``), each moved
    along its own pixel's ray to the median depth of the valid pixels *of the mask* in its ``size`` x ``size`` window
    (pixels; odd): the range noise filtered as in :func:`denoised_points`, but a window at the target's silhouette
    reads none of the background behind it, so the target keeps its visible top and sides. None without a depth
    image, intrinsics or a mask."""
    if not (isinstance(size, (int, np.integer)) and size >= 1 and size % 2 == 1):
        raise ObservationError(f"masked_median_points: size must be an odd window side in pixels; got {size!r}")
    if obs.depth is None or obs.K is None or obs.pixel_index is None or obs.mask is None:
        return None
    mask = np.asarray(obs.mask, dtype=bool).reshape(obs.depth.shape)
    d = median_depth(np.where(mask & np.isfinite(obs.depth) & (obs.depth > 0), obs.depth, 0.0), int(size))
    index = obs.pixel_index[obs.point_mask]
    cam = backproject(d, obs.K)[index]
    T = obs.transform_camera_to_world
    world = cam @ T[:3, :3].T + T[:3, 3]
    return np.where((cam[:, 2] > 0)[:, None], world, obs.points[obs.point_mask])


def _median_depth_numpy(depth: np.ndarray, size: int = 5) -> np.ndarray:
    """:func:`median_depth` through a stack of shifted images (vectorised)."""
    h, w = depth.shape
    r = size // 2
    padded = np.pad(np.where(depth > 0, depth, np.nan), r, mode="edge")
    stack = np.stack([padded[i : i + h, j : j + w] for i in range(size) for j in range(size)])
    with np.errstate(all="ignore"):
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


def _tilt_deg(normal: np.ndarray) -> float:
    return float(np.degrees(np.arccos(min(1.0, abs(float(normal[2]))))))


def _plane_normal(points: np.ndarray) -> np.ndarray:
    """The unit normal of the least-squares plane through ``points`` (the smallest principal axis)."""
    centred = points - points.mean(axis=0)
    return np.linalg.eigh(centred.T @ centred)[1][:, 0]


def dominant_plane(
    points: np.ndarray, threshold: float = 0.01, iterations: int = 200, seed: int = 0
) -> tuple[np.ndarray, float] | None:
    """The plane holding the most points (RANSAC on at most 3000 of them, ``threshold`` m from it, seeded):
    its unit normal (least squares through its inliers) and the fraction of points it holds; None for fewer
    than 50 points."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) < 50:
        return None
    rng = np.random.default_rng(seed)
    sample = points[rng.choice(len(points), min(3000, len(points)), replace=False)]
    best, best_count = None, 0
    for _ in range(iterations):
        a, b, c = sample[rng.choice(len(sample), 3, replace=False)]
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n)
        if norm < 1e-9:
            continue
        inliers = np.abs((sample - a) @ (n / norm)) <= threshold
        if inliers.sum() > best_count:
            best, best_count = inliers, int(inliers.sum())
    if best is None:
        return None
    return _plane_normal(sample[best]), best_count / len(sample)


@dataclass(frozen=True)
class SceneProblem:
    """Why a cloud gives the planner nothing to grasp: ``cause`` is ``"no_support_plane"`` or ``"no_target"``
    (:data:`grasp_opt.result.NO_GRASP_CAUSES`), ``reason`` says what was found and the fix."""

    cause: str
    reason: str


_FRAME_FIX = (
    "the points are probably in the camera frame (x right, y down, z along the optical axis), not the world "
    "frame (z up). Pass the camera's pose so that they are moved to the world: "
    "Observation.from_camera_points(points, transform_camera_to_world) or Observation.load(path, "
    "transform_camera_to_world=T); without a calibrated pose, "
    "grasp_opt.perception.camera_pose.pose_from_support(points) finds one from the table"
)


def check_scene(cloud: PreparedCloud) -> SceneProblem | None:
    """What stops any grasp method on ``cloud``, or None. The planner grasps objects standing on a horizontal
    support (world z up):

    - ``no_support_plane``: no height band holds the support (:func:`support_height`); the band found is a
      slice of a plane tilted more than :data:`MAX_SUPPORT_TILT_DEG`; or more points lie below the band than in
      it, or it is narrower than :data:`MIN_SUPPORT_EXTENT_M` (an object's own flat part). Where the band or the
      cloud's dominant plane (:func:`dominant_plane`) is tilted, the reason says the cloud is probably in the
      camera frame and how to move it (for a depth image with a camera pose: that the camera looks elsewhere
      or the pose is wrong), unless the whole cloud is smaller than twice :data:`MIN_SUPPORT_EXTENT_M` (then:
      cropped to the object);
    - ``no_target``: fewer than :data:`MIN_TARGET_POINTS` of the target's denoised points (the mask's; every
      point without a mask) lie more than :data:`SUPPORT_BAND_M` above the support: a bare table. A mask
      without 3-D points (a dark target, or an empty mask) is left to the methods, which know what to do.

    A support plane wider than :data:`MAX_SUPPORT_WIDTH_M` warns (:class:`~grasp_opt.errors.ImplausibleInputWarning`).
    """
    pts = cloud.points
    z = cloud.support_z
    size = np.percentile(pts, 98, axis=0) - np.percentile(pts, 2, axis=0)
    cropped = (
        f"no support plane: the cloud spans only {size[0]:.2f} x {size[1]:.2f} x {size[2]:.2f} m (a cloud cropped "
        "to the object?). The planner grasps objects standing on a support: pass the whole sensor frame, table "
        "included, in the world frame (z up)"
    )

    obs = cloud.observation
    posed = obs.depth is not None and not np.allclose(obs.transform_camera_to_world, np.eye(4))

    def tilted(what: str, tilt: float) -> SceneProblem:
        if size.max() < 2 * MIN_SUPPORT_EXTENT_M:
            return SceneProblem("no_support_plane", cropped)
        if posed:  # a depth image moved by a camera pose: the camera looks elsewhere, or the pose is wrong
            return SceneProblem(
                "no_support_plane",
                f"no support plane: the camera does not see one: {what} is tilted {tilt:.0f} deg from horizontal "
                "in the world frame (a wall?). Point the camera at the table, or check the rotation of "
                "transform_camera_to_world (the camera's pose in the world, z up)",
            )
        return SceneProblem(
            "no_support_plane",
            f"no support plane: {what} is tilted {tilt:.0f} deg from horizontal in the world frame. Either the "
            "camera does not see the table, or " + _FRAME_FIX,
        )

    if z is None:
        plane = dominant_plane(pts)
        if plane is not None and plane[1] >= 0.15 and _tilt_deg(plane[0]) > MAX_SUPPORT_TILT_DEG:
            return tilted(
                f"no horizontal plane holds 15% of the points, and the dominant plane ({plane[1]:.0%} of the points)",
                _tilt_deg(plane[0]),
            )
        if size.max() < 2 * MIN_SUPPORT_EXTENT_M:
            return SceneProblem("no_support_plane", cropped)
        return SceneProblem(
            "no_support_plane",
            "no support plane: the camera does not see one (no horizontal plane holds 15% of the points). The "
            "planner grasps objects standing on a support: point the camera at the table and pass the whole "
            "sensor frame, table included, in the world frame (z up)",
        )
    band = pts[np.abs(pts[:, 2] - z) <= 1.5 * 0.02]
    tilt = _tilt_deg(_plane_normal(band))
    if tilt > MAX_SUPPORT_TILT_DEG:
        return tilted(
            f"the densest height band (z = {z:.3f} m, {len(band) / len(pts):.0%} of the points) is a "
            "slice of a plane that",
            tilt,
        )
    below = int((pts[:, 2] < z - SUPPORT_BAND_M).sum())
    extent = np.percentile(band[:, :2], 98, axis=0) - np.percentile(band[:, :2], 2, axis=0)
    if below > len(band) or extent.min() < MIN_SUPPORT_EXTENT_M:
        return SceneProblem(
            "no_support_plane",
            f"no support plane: the densest horizontal band (z = {z:.3f} m) spans {extent[0]:.2f} x {extent[1]:.2f} m "
            f"with {below} points below it and {len(band)} in it: it is an object's own flat part (a cloud cropped "
            "to the object?), not the surface the objects stand on. The planner grasps objects standing on a "
            "support: pass the whole sensor frame, table included",
        )
    if extent.max() > MAX_SUPPORT_WIDTH_M:
        K = cloud.observation.K
        focal = "" if K is None else f" (fx {K[0, 0]:.0f}, fy {K[1, 1]:.0f} px)"
        warnings.warn(
            ImplausibleInputWarning(
                f"the support plane spans {extent[0]:.1f} x {extent[1]:.1f} m (2nd to 98th percentile), wider "
                f"than {MAX_SUPPORT_WIDTH_M:.0f} m: check the intrinsics{focal} (a focal length too short spreads "
                "the points) and the depth unit"
            ),
            stacklevel=3,
        )
    mask = cloud.observation.point_mask
    if mask is not None and not mask.any():
        return None
    target = pts if mask is None else pts[mask]
    above = int((target[:, 2] > z + SUPPORT_BAND_M).sum())
    if above >= MIN_TARGET_POINTS:
        return None
    what = "the target mask's" if mask is not None else "the cloud's"
    reason = (
        f"no target: nothing stands on the support plane (z = {z:.3f} m): {above} of {what} {len(target)} points "
        f"lie more than {SUPPORT_BAND_M * 100:.1f} cm above it, at least {MIN_TARGET_POINTS} are needed"
    )
    obs = cloud.observation
    posed = obs.depth is not None or obs.metadata.get("file_frame") == "camera"  # moved to the world by its pose
    if below >= max(MIN_TARGET_POINTS, 0.05 * len(pts)) and posed:
        reason += f"; {below} points lie below it (the floor, or another surface lower than the table)"
    elif below >= max(MIN_TARGET_POINTS, 0.05 * len(pts)):
        reason += (
            f"; {below} points lie below it: if the cloud is upside down (in the camera frame the objects lie "
            "nearer the camera, below the table), " + _FRAME_FIX
        )
    return SceneProblem("no_target", reason)
