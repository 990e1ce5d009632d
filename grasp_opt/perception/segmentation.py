"""Target segmentation: the support plane removed, the rest clustered, one cluster picked as the target.

:func:`segment` works on an :class:`~grasp_opt.perception.observation.Observation` alone (no simulator, no detector):

1. denoise: with a depth image, a ``median_px`` x ``median_px`` median of the depth (sensor holes filled from
   their nearest valid pixel first; a pixel the median moves by more than :data:`EDGE_JUMP_M` keeps its raw
   depth); without one, the mean of each point's 16 nearest neighbours (:func:`grasp_opt.perception.cloud.knn_mean`);
2. support: the dominant horizontal plane (world z up): :func:`grasp_opt.perception.cloud.support_height` seeds it, a
   least-squares plane ``z = a x + b y + c`` through the points near it refines it, and a plane tilted by
   more than ``max_tilt_deg`` is refused. Points at most ``plane_tolerance_m`` above it, and all below it,
   are support; where the observation has an RGB image and ``color_link`` is set, a point higher than
   ``color_tolerance_m`` whose colour is unlike the support's is not (the low rim of a plate);
3. clusters: the other points linked by pairs closer than ``link_radius_m`` (connected components); with
   colours, a pair whose chromaticities ``(r, g, b) / (r + g + b)`` differ by more than ``color_link`` is not
   linked, which separates touching objects of different colours. A component holding fewer than
   ``min_cluster_points`` points higher than ``plane_tolerance_m`` is noise;
4. target: the cluster the caller names: a depth pixel ``(u, v)``, a world point ``(x, y, z)`` or
   ``"center"`` (the cluster nearest the optical axis by angle). A named pixel that returned no depth, with no
   cluster pixel in its window, names the region of no-return pixels connected to it where that region is
   closed (it does not touch the image border) and holds between ``min_cluster_points`` and
   ``max_dark_fraction`` of the image: a dark object seen only as its silhouette (``Segmentation.dark`` is
   True; its mask has pixels but no points);
5. mask: the target's points on the depth grid (``obs.pixel_index``) and, with ``fill_holes``, the pixels
   its mask encloses (a bowl's floor, a patch without return), but for those of another cluster or, with
   colours, of another colour (the table seen through a ring).

Failure to find a target is a :class:`Segmentation` with a ``status`` and ``reason``; malformed arguments
raise :class:`~grasp_opt.errors.ObservationError`.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from grasp_opt.errors import ObservationError
from grasp_opt.perception.cloud import knn_mean, support_height
from grasp_opt.perception.observation import Observation, backproject

__all__ = [
    "SEGMENTATION_STATUSES",
    "Segmentation",
    "SegmenterConfig",
    "segment",
    "with_target",
]

#: A pixel whose depth the median moves by more than this (m) is at a silhouette and keeps its raw depth.
EDGE_JUMP_M = 0.05
#: What :attr:`Segmentation.status` can be.
SEGMENTATION_STATUSES = ("ok", "no_support_plane", "no_cluster", "no_target_cluster")
_CENTER = "center"


@dataclass(frozen=True)
class SegmenterConfig:
    """Settings of :func:`segment` (defaults for a SwissRanger-like sensor: 176 x 144 pixels, 2 cm depth noise,
    objects 0.6 to 1.2 m away)."""

    plane_tolerance_m: float = 0.012  # [m] points at most this far above the support plane are support ...
    color_tolerance_m: float = 0.005  # [m] ... unless higher than this and of a colour unlike the support's
    link_radius_m: float = 0.015  # [m] points closer than this are linked into one cluster
    min_cluster_points: int = 30  # components with fewer points are noise
    pixel_window_px: int = 4  # [px] half-width of the window searched around a named pixel for a cluster
    max_target_distance_m: float = 0.1  # [m] a named pixel's ray or point farther from every cluster: no target
    support_bin_m: float = 0.02  # [m] height bin of the support histogram, and the band of the plane fit
    support_min_fraction: float = 0.15  # the support's bin holds at least this fraction of the points
    max_tilt_deg: float = 5.0  # [deg] a support plane tilted more than this from horizontal is refused
    median_px: int = 5  # [px] side of the depth median (odd; 1: no denoising)
    color_link: float | None = 0.08  # chromaticity distance that unlinks two points (None: geometry only)
    fill_holes: bool = True  # add the pixels the target's mask encloses
    max_dark_fraction: float = 0.2  # a named no-return region larger than this share of the image is not a target

    def validate(self) -> SegmenterConfig:
        """Raise :class:`ObservationError` naming the first bad setting; return ``self``."""
        positive = ("plane_tolerance_m", "color_tolerance_m", "link_radius_m", "max_target_distance_m", "support_bin_m")
        for name in positive:
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ObservationError(f"SegmenterConfig.{name} must be a positive distance in metres; got {value!r}")
        if not (isinstance(self.min_cluster_points, int | np.integer) and self.min_cluster_points >= 1):
            raise ObservationError(
                f"SegmenterConfig.min_cluster_points must be an integer >= 1; got {self.min_cluster_points!r}"
            )
        if not (isinstance(self.pixel_window_px, int | np.integer) and self.pixel_window_px >= 0):
            raise ObservationError(
                f"SegmenterConfig.pixel_window_px must be an integer >= 0; got {self.pixel_window_px!r}"
            )
        if not (isinstance(self.median_px, int | np.integer) and self.median_px >= 1 and self.median_px % 2 == 1):
            raise ObservationError(f"SegmenterConfig.median_px must be an odd integer >= 1; got {self.median_px!r}")
        if not (0.0 < self.max_dark_fraction <= 1.0):
            raise ObservationError(
                f"SegmenterConfig.max_dark_fraction must be in (0, 1]; got {self.max_dark_fraction!r}"
            )
        if not (0.0 < self.support_min_fraction <= 1.0):
            raise ObservationError(
                f"SegmenterConfig.support_min_fraction must be in (0, 1]; got {self.support_min_fraction!r}"
            )
        if not (0.0 <= self.max_tilt_deg < 90.0):
            raise ObservationError(
                f"SegmenterConfig.max_tilt_deg must be in [0, 90) degrees; got {self.max_tilt_deg!r}"
            )
        if self.color_link is not None and not (np.isfinite(self.color_link) and self.color_link > 0):
            raise ObservationError(
                f"SegmenterConfig.color_link must be a positive chromaticity distance or None; got {self.color_link!r}"
            )
        return self


@dataclass(frozen=True, eq=False)
class Segmentation:
    """What :func:`segment` found. Clusters are numbered by size, 0 the largest; -1 is support or noise.

    - ``status``: one of :data:`SEGMENTATION_STATUSES`; ``reason`` says why in words ("" when ``ok``);
    - ``mask``: ``(H, W)`` bool on the depth grid, the target's pixels (None for an observation without a
      depth image); ``point_mask``: ``(N,)`` bool, the target's points (rows of ``obs.points``);
    - ``labels``: ``(N,)`` int, each point's cluster; ``cluster_sizes``: ``(n_clusters,)`` points per cluster;
    - ``support_z``: the support plane's height (world z, m) under the cloud's support points, None without
      one; ``support_plane``: ``(a, b, c)`` of ``z = a x + b y + c`` (m), None without one;
    - ``target_label``: the target's cluster (-1 without a target); ``target_distance_m``: how far the named
      point, or the named pixel's ray or the optical axis, passes from that cluster (m; 0 where a pixel of the
      window is on it), NaN without a target;
    - ``dark``: the target returned no depth: ``mask`` is its no-return silhouette and ``point_mask`` is empty;
    - ``timings``: seconds per step.
    """

    status: str
    reason: str
    mask: np.ndarray | None = field(repr=False)
    point_mask: np.ndarray = field(repr=False)
    labels: np.ndarray = field(repr=False)
    cluster_sizes: np.ndarray = field(repr=False)
    support_z: float | None
    support_plane: tuple[float, float, float] | None
    n_clusters: int
    target_label: int
    target_distance_m: float
    timings: dict[str, float] = field(default_factory=dict, repr=False)
    dark: bool = False

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def n_target_points(self) -> int:
        return int(np.count_nonzero(self.point_mask))


# ---------------------------------------------------------------------------------------------- public API
def segment(
    obs: Observation, target: str | tuple | np.ndarray = _CENTER, config: SegmenterConfig | None = None
) -> Segmentation:
    """Find the object the caller names in ``obs`` (see the module docstring for the steps).

    ``target``: ``"center"`` (the cluster nearest the optical axis), a depth pixel ``(u, v)`` (column, row;
    the cluster at that pixel, else the nearest cluster pixel within ``pixel_window_px``, else the cluster
    nearest the pixel's ray), or a world point ``(x, y, z)`` in metres (the cluster of the nearest clustered
    point). A pixel or point farther than ``max_target_distance_m`` from every cluster gives the status
    ``"no_target_cluster"``. Raises :class:`ObservationError` for a malformed ``target`` or ``config``.
    """
    cfg = (config or SegmenterConfig()).validate()
    if not isinstance(obs, Observation):
        raise ObservationError(f"segment needs a grasp_opt.Observation; got {type(obs).__name__}")
    obs.check()
    kind, where = _parse_target(obs, target)
    timings: dict[str, float] = {}
    t = time.perf_counter()
    has_grid = obs.depth is not None and obs.K is not None and obs.pixel_index is not None
    points = _denoised(obs, cfg.median_px) if has_grid else knn_mean(obs.points)
    n = len(points)
    labels = np.full(n, -1, dtype=np.int64)
    plane, support_z, sizes = None, None, np.zeros(0, np.int64)  # what is found, step by step

    def result(status, reason, point_mask=None, grid=None, label=-1, distance=np.nan, dark=False) -> Segmentation:
        if point_mask is None:
            point_mask = np.zeros(n, dtype=bool)
            grid = np.zeros(obs.depth.shape, dtype=bool) if has_grid else None
        timings["total"] = sum(timings.values())
        return Segmentation(
            status=status,
            reason=reason,
            mask=grid,
            point_mask=point_mask,
            labels=labels,
            cluster_sizes=sizes,
            support_z=support_z,
            support_plane=plane,
            n_clusters=len(sizes),
            target_label=int(label),
            target_distance_m=float(distance),
            timings=timings,
            dark=dark,
        )

    t = _lap(timings, "denoise", t)
    plane, why = _support_plane(points, cfg)
    t = _lap(timings, "support", t)
    if plane is None:
        return result("no_support_plane", why)
    a, b, c = plane
    height = points[:, 2] - (a * points[:, 0] + b * points[:, 1] + c)
    support_z = float(np.median(points[np.abs(height) <= cfg.support_bin_m, 2]))

    colours = None
    above = height > cfg.plane_tolerance_m
    if cfg.color_link is not None and _has_rgb(obs):
        low = (height > cfg.color_tolerance_m) & ~above
        support_rows = np.flatnonzero(np.abs(height) <= cfg.plane_tolerance_m)[::4]  # a sample of the support
        colours = np.full((n, 3), np.nan, dtype=np.float32)
        rows = np.flatnonzero(above | low)
        colours[rows] = _chromaticity(obs, points[rows])
        colours[support_rows] = _chromaticity(obs, points[support_rows])
        low_rows = np.flatnonzero(low)
        above[low_rows] = _unlike_support(colours[low_rows], colours[support_rows], cfg)
    above = np.flatnonzero(above)
    labels[above] = _clusters(points[above], height[above], cfg, None if colours is None else colours[above])
    sizes = np.bincount(labels[labels >= 0]) if np.any(labels >= 0) else sizes
    t = _lap(timings, "cluster", t)
    if kind == "pixel":
        dark = _dark_region(obs, labels, where, cfg)
        if dark is not None:
            _lap(timings, "target", t)
            return result("ok", "", np.zeros(n, dtype=bool), dark, -1, 0.0, dark=True)
    if len(sizes) == 0:
        return result(
            "no_cluster",
            f"no group of points linked within {cfg.link_radius_m * 1000:.0f} mm holds {cfg.min_cluster_points} "
            f"points higher than {cfg.plane_tolerance_m * 1000:.0f} mm above the support plane "
            f"({np.count_nonzero(height > cfg.plane_tolerance_m)} such points in all)",
        )

    label, distance = _pick(obs, points, labels, len(sizes), kind, where, cfg)
    t = _lap(timings, "target", t)
    if distance > cfg.max_target_distance_m and kind != _CENTER:
        return result(
            "no_target_cluster",
            f"the named {kind} is {distance:.3f} m from the nearest cluster (cluster {label}, {sizes[label]} points); "
            f"at most max_target_distance_m = {cfg.max_target_distance_m} m is accepted",
        )
    point_mask = labels == label
    grid = _grid_mask(obs, point_mask) if has_grid else None
    if has_grid and cfg.fill_holes:
        grid, point_mask = _fill_holes(obs, points, labels, label, colours, cfg)
        t = _lap(timings, "fill_holes", t)
    return result(status="ok", reason="", point_mask=point_mask, grid=grid, label=label, distance=distance)


def _lap(timings: dict[str, float], name: str, start: float) -> float:
    now = time.perf_counter()
    timings[name] = now - start
    return now


def with_target(obs: Observation, segmentation: Segmentation) -> Observation:
    """A copy of ``obs`` whose ``mask`` is ``segmentation.mask`` (the other fields shared, not copied).

    Raises :class:`ObservationError` where the segmentation found no target, where ``obs`` has no depth image
    (an observation's mask lives on the depth grid: select ``obs.points[segmentation.point_mask]`` instead),
    or where the segmentation was made from an observation of another size.
    """
    if not segmentation.ok:
        raise ObservationError(
            f"the segmentation found no target (status {segmentation.status!r}: {segmentation.reason}); check "
            "segmentation.ok before attaching it, or name the target another way"
        )
    if obs.depth is None or segmentation.mask is None:
        raise ObservationError(
            "with_target needs an observation with a depth image (a mask lives on the depth grid); for a bare point "
            "cloud select obs.points[segmentation.point_mask]"
        )
    if segmentation.mask.shape != obs.depth.shape or len(segmentation.point_mask) != obs.n_points:
        raise ObservationError(
            f"the segmentation's mask is {segmentation.mask.shape} over {len(segmentation.point_mask)} points but the "
            f"observation's depth is {obs.depth.shape} over {obs.n_points} points: segment this observation"
        )
    return dataclasses.replace(obs, mask=segmentation.mask.copy())


# ---------------------------------------------------------------------------------------------- steps
def _parse_target(obs: Observation, target) -> tuple[str, np.ndarray | None]:
    """``("center", None)``, ``("pixel", [u, v])`` (ints, inside the image) or ``("point", [x, y, z])``."""
    if isinstance(target, str):
        if target != _CENTER:
            raise ObservationError(
                f"target {target!r} is not known: pass 'center', a depth pixel (u, v) or a world point (x, y, z) in m"
            )
        return _CENTER, None
    try:
        arr = np.asarray(target, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as e:
        raise ObservationError(
            f"target must be 'center', a depth pixel (u, v) or a world point (x, y, z) in m; got {target!r}"
        ) from e
    if isinstance(target, bool) or arr.size not in (2, 3) or not np.all(np.isfinite(arr)):
        raise ObservationError(
            f"target must be 'center', a depth pixel (u, v) or a world point (x, y, z) in m, finite; got {target!r}"
        )
    if arr.size == 3:
        return "point", arr
    if obs.depth is None or obs.K is None or obs.pixel_index is None:
        raise ObservationError(
            "target is a pixel (u, v) but the observation has no depth image to index: name a world point (x, y, z) "
            "or 'center'"
        )
    h, w = obs.depth.shape
    u, v = (int(round(x)) for x in arr)
    if not (0 <= u < w and 0 <= v < h):
        raise ObservationError(
            f"target pixel (u, v) = ({arr[0]:g}, {arr[1]:g}) is outside the {w} x {h} depth image: u is the column "
            f"(0 to {w - 1}), v the row (0 to {h - 1})"
        )
    return "pixel", np.array([u, v])


def _median(image: np.ndarray, size: int) -> np.ndarray:
    """``size`` x ``size`` median of an image without holes (edges repeated)."""
    if size == 1:
        return image
    h, w = image.shape
    r = size // 2
    padded = np.pad(image, r, mode="edge")
    stack = np.stack([padded[i : i + h, j : j + w] for i in range(size) for j in range(size)])
    return np.partition(stack, size * size // 2, axis=0)[size * size // 2]


def _denoised(obs: Observation, size: int) -> np.ndarray:
    """``obs.points`` with their depth replaced by the median of the hole-filled depth image (world, m)."""
    depth = obs.depth
    valid = depth > 0
    nearest = ndimage.distance_transform_edt(~valid, return_distances=False, return_indices=True)
    med = _median(depth[nearest[0], nearest[1]], size)
    med = np.where(np.abs(med - depth) <= EDGE_JUMP_M, med, depth)
    cam = backproject(med, obs.K)[obs.pixel_index]
    T = obs.transform_camera_to_world
    return cam @ T[:3, :3].T + T[:3, 3]


def _support_plane(points: np.ndarray, cfg: SegmenterConfig) -> tuple[tuple[float, float, float] | None, str]:
    """The support plane ``(a, b, c)`` of ``z = a x + b y + c``, or None and why."""
    z0 = support_height(points, bin_m=cfg.support_bin_m, min_fraction=cfg.support_min_fraction)
    if z0 is None:
        return None, (
            f"no horizontal plane: no {cfg.support_bin_m * 100:.0f} cm height band holds "
            f"{cfg.support_min_fraction:.0%} of the points (is the world frame z up?)"
        )
    a = b = 0.0
    c = z0
    for _ in range(2):
        near = np.abs(points[:, 2] - (a * points[:, 0] + b * points[:, 1] + c)) <= cfg.support_bin_m
        p = points[near]
        A = np.c_[p[:, :2], np.ones(len(p))]
        (a, b, c), *_ = np.linalg.lstsq(A, p[:, 2], rcond=None)
    tilt = float(np.degrees(np.arctan(np.hypot(a, b))))
    if tilt > cfg.max_tilt_deg:
        return None, f"the densest height band is a plane tilted {tilt:.1f} deg from horizontal (max_tilt_deg)"
    return (float(a), float(b), float(c)), ""


def _has_rgb(obs: Observation) -> bool:
    return obs.rgb is not None and obs.rgb_K is not None and obs.transform_rgb_camera_to_world is not None


def _chromaticity(obs: Observation, points: np.ndarray) -> np.ndarray:
    """Each point's colour in the RGB image (nearest pixel) as chromaticity ``(r + 1, g + 1, b + 1) / (r + g +
    b + 3)``, ``(M, 3)`` float32; NaN where the point projects outside the image."""
    T = obs.transform_rgb_camera_to_world
    cam = (points - T[:3, 3]) @ T[:3, :3]
    K = obs.rgb_K
    z = np.where(cam[:, 2] > 1e-6, cam[:, 2], np.nan)
    with np.errstate(invalid="ignore"):
        u = np.rint(K[0, 0] * cam[:, 0] / z + K[0, 2])
        v = np.rint(K[1, 1] * cam[:, 1] / z + K[1, 2])
    h, w = obs.rgb.shape[:2]
    inside = (u >= 0) & (u < w) & (v >= 0) & (v < h)
    out = np.full((len(points), 3), np.nan, dtype=np.float32)
    rgb = obs.rgb[v[inside].astype(np.int64), u[inside].astype(np.int64)].astype(np.float32) + 1.0
    out[inside] = rgb / rgb.sum(axis=1, keepdims=True)
    return out


def _unlike_support(colours: np.ndarray, support_colours: np.ndarray, cfg: SegmenterConfig) -> np.ndarray:
    """``(M,)`` bool: which ``colours`` are farther from the support's median colour than ``color_link`` and
    than 95 % of ``support_colours`` are (a textured support widens the bound); a point without a colour
    (NaN) is not."""
    support_colours = support_colours[np.isfinite(support_colours[:, 0])]
    if len(support_colours) == 0:
        return np.zeros(len(colours), dtype=bool)
    ref = np.median(support_colours, axis=0)
    spread = float(np.percentile(np.linalg.norm(support_colours - ref, axis=1), 95))
    return np.linalg.norm(colours - ref, axis=1) > max(cfg.color_link, spread)


def _clusters(points: np.ndarray, height: np.ndarray, cfg: SegmenterConfig, colours: np.ndarray | None) -> np.ndarray:
    """Cluster of each point, numbered by size (0 the largest), -1 for noise: the components of the link graph
    (see the module docstring) holding at least ``min_cluster_points`` points higher than ``plane_tolerance_m``
    above the support (``height``, m)."""
    n = len(points)
    if n == 0:
        return np.zeros(0, np.int64)
    pairs = cKDTree(points).query_pairs(cfg.link_radius_m, output_type="ndarray")
    if colours is not None and len(pairs):
        diff = colours[pairs[:, 0]] - colours[pairs[:, 1]]
        unlike = np.einsum("ij,ij->i", diff, diff) > cfg.color_link**2  # False for NaN: no colour, no cut
        pairs = pairs[~unlike]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, comp = connected_components(graph, directed=False)
    seeds = np.bincount(comp, weights=height > cfg.plane_tolerance_m, minlength=comp.max() + 1)
    labels = np.where(seeds[comp] >= cfg.min_cluster_points, comp, -1)
    return _renumber(labels)


def _renumber(labels: np.ndarray) -> np.ndarray:
    """Labels renumbered by cluster size (0 the largest; ties by old label), -1 kept."""
    ok = labels >= 0
    if not ok.any():
        return labels
    sizes = np.bincount(labels[ok])
    present = np.flatnonzero(sizes)
    order = present[np.lexsort((present, -sizes[present]))]
    rank = np.full(len(sizes), -1, np.int64)
    rank[order] = np.arange(len(order))
    out = labels.copy()
    out[ok] = rank[labels[ok]]
    return out


def _pick(obs, points, labels, n_clusters, kind, where, cfg) -> tuple[int, float]:
    """The named cluster and its distance from what named it (see :attr:`Segmentation.target_distance_m`)."""
    clustered = np.flatnonzero(labels >= 0)
    if kind == "point":
        dist, i = cKDTree(points[clustered]).query(where)
        return int(labels[clustered[i]]), float(dist)
    origin = obs.camera_position
    R = obs.transform_camera_to_world[:3, :3]
    if kind == "pixel":
        h, w = obs.depth.shape
        u, v = (int(x) for x in where)
        image = np.full(h * w, -1, np.int64)
        image[obs.pixel_index] = labels
        image = image.reshape(h, w)
        r = cfg.pixel_window_px
        v0, u0 = max(v - r, 0), max(u - r, 0)
        window = image[v0 : v + r + 1, u0 : u + r + 1]
        vv, uu = np.nonzero(window >= 0)
        if len(vv):
            k = int(np.argmin((vv + v0 - v) ** 2 + (uu + u0 - u) ** 2))
            return int(window[vv[k], uu[k]]), 0.0
        K = obs.K
        direction = R @ np.array([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], 1.0])
    else:
        direction = R[:, 2]
    direction = direction / np.linalg.norm(direction)
    rel = points[clustered] - origin
    along = rel @ direction
    perp = np.linalg.norm(rel - along[:, None] * direction, axis=1)
    front = along > 1e-6
    score = np.where(front, perp / np.where(front, along, 1.0) if kind == _CENTER else perp, np.inf)
    best = np.full(n_clusters, np.inf)
    np.minimum.at(best, labels[clustered], score)
    label = int(np.argmin(best))
    mine = labels[clustered] == label
    return label, float(perp[mine][np.argmin(score[mine])])


def _dark_region(obs: Observation, labels: np.ndarray, where, cfg: SegmenterConfig) -> np.ndarray | None:
    """The closed region of no-return pixels at the named pixel ``(u, v)``, ``(H, W)`` bool, or None where the pixel
    returned depth, a cluster pixel lies in its window, or the region is open or of an implausible size."""
    h, w = obs.depth.shape
    u, v = (int(x) for x in where)
    if obs.depth[v, u] > 0:
        return None
    image = np.full(h * w, -1, np.int64)
    image[obs.pixel_index] = labels
    r = cfg.pixel_window_px
    if np.any(image.reshape(h, w)[max(v - r, 0) : v + r + 1, max(u - r, 0) : u + r + 1] >= 0):
        return None
    regions, _ = ndimage.label(obs.depth <= 0)
    region = regions == regions[v, u]
    size = int(np.count_nonzero(region))
    border = region[0].any() or region[-1].any() or region[:, 0].any() or region[:, -1].any()
    if border or not (cfg.min_cluster_points <= size <= cfg.max_dark_fraction * h * w):
        return None
    return region


def _grid_mask(obs: Observation, point_mask: np.ndarray) -> np.ndarray:
    """The pixels of the masked points on the depth grid, ``(H, W)`` bool."""
    grid = np.zeros(obs.depth.size, dtype=bool)
    grid[obs.pixel_index[point_mask]] = True
    return grid.reshape(obs.depth.shape)


def _fill_holes(
    obs: Observation,
    points: np.ndarray,
    labels: np.ndarray,
    label: int,
    colours: np.ndarray | None,
    cfg: SegmenterConfig,
) -> tuple[np.ndarray, np.ndarray]:
    """The target's mask ``(H, W)`` and points ``(N,)`` with the pixels the mask encloses: those without a point,
    and those whose point is in no cluster and (with colours) not farther than ``color_link`` from the target's
    median colour."""
    target = labels == label
    grid = _grid_mask(obs, target)
    enclosed = ndimage.binary_fill_holes(grid) & ~grid
    has_point = np.zeros(obs.depth.size, dtype=bool)
    has_point[obs.pixel_index] = True
    rows = np.flatnonzero(enclosed.reshape(-1)[obs.pixel_index] & (labels < 0))
    if colours is not None and len(rows):
        ref = np.nanmedian(colours[target], axis=0)
        hole_colours = colours[rows]
        missing = np.isnan(hole_colours[:, 0])
        hole_colours[missing] = _chromaticity(obs, points[rows[missing]])
        rows = rows[~(np.linalg.norm(hole_colours - ref, axis=1) > cfg.color_link)]
    point_mask = target.copy()
    point_mask[rows] = True
    grid |= enclosed & ~has_point.reshape(grid.shape)
    grid.reshape(-1)[obs.pixel_index[rows]] = True
    return grid, point_mask
