"""What the robot sees: :class:`Observation` (a cloud in the world frame, and where it came from).

Frames and units: ``points`` are ``(N, 3)`` float64 metres in the **world** frame. Cameras follow the OpenCV
convention (x right, y down, z forward); ``transform_camera_to_world`` is the depth camera's pose. A depth
image holds z-depth in metres along the optical axis, 0 (or NaN) where the sensor gave no return.
``K`` is the 3x3 pinhole matrix with pixel centres at integer coordinates (u right, v down).

Validation on construction: an empty cloud or one of fewer than :data:`MIN_CLOUD_POINTS` points, NaN/inf in
a point array, coordinates that look like centimetres or millimetres (with the factor to divide by), an
image/mask whose size does not match the intrinsics, or an image that is transposed against ``K``'s
principal point raise :class:`ObservationError`.
Repeated rows of a point array are kept once (``dropped_duplicate``).
Sensor holes in a depth image (0, NaN, inf, and :data:`NO_RETURN_M`, the 65535 "no return" code of 16-bit
millimetre files) are not errors: they are dropped and counted in ``dropped_invalid``. Points farther than
``max_range`` from the camera (:data:`DEFAULT_MAX_RANGE_M` unless the caller says otherwise; None keeps every
point) are dropped and counted in ``dropped_far`` (more than :data:`FAR_WARNING_FRACTION` of them warns).
Intrinsics whose field of view is implausibly wide
(:data:`MAX_FIELD_OF_VIEW_DEG`) warn with :class:`~grasp_opt.errors.ImplausibleInputWarning`.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from grasp_opt.errors import ImplausibleInputWarning, ObservationError
from grasp_opt.perception.io import (
    FRAMES,
    calibration_inputs,
    check_calibrated_size,
    drop_nan_rows,
    load_depth,
    note_calibration,
    read_pcd,
    read_ply,
)

__all__ = [
    "DEFAULT_MAX_RANGE_M",
    "MAX_FIELD_OF_VIEW_DEG",
    "MIN_CLOUD_POINTS",
    "NO_RETURN_M",
    "Observation",
    "backproject",
    "load_observation",
    "project",
    "save_observation",
    "unit_advice",
]

#: A cloud (or depth image, or camera translation) whose median distance exceeds this many "metres" is taken
#: for another unit: centimetres up to :data:`CENTIMETRE_LIMIT`, millimetres beyond (see :func:`unit_advice`).
MILLIMETRE_SUSPICION_M = 30.0
#: The least median depth (m) a depth image may have: no depth sensor measures closer than a few centimetres (the
#: nearest, short-range stereo, about 0.1 m), so a median below this is metres divided by 1000 (metre numbers loaded
#: as millimetres) or another unit slip.
MIN_MEDIAN_DEPTH_M = 0.05
#: The boundary between "looks like centimetres" and "looks like millimetres": a tabletop scene lies about
#: 0.3 to 2.5 m from the camera or the robot, i.e. 30 to 250 in centimetres and 300 to 2500 in millimetres.
CENTIMETRE_LIMIT = 250.0
#: The fewest valid points an observation may hold. The support-plane fit and the features use
#: neighbourhoods of tens of points, and a sensor frame holds thousands (176 x 144 = 25344 pixels on the
#: SwissRanger-like sensor); a cloud of fewer points is a cropping or loading mistake, not a scene.
MIN_CLOUD_POINTS = 100
#: Points farther than this from the camera (m) are dropped by default (``max_range``). Tabletop depth sensors
#: measure up to 4 to 10 m (Kinect v1 4.5 m, SwissRanger SR4000 5 or 10 m, RealSense D435 about 10 m), the
#: scene lies within 2.5 m and the arm reaches about 1 m: a point beyond is a multipath or no-return artefact
#: (65.535 m is a 16-bit file's 65535 mm code), and a single one, kilometres out, stretches the voxel grids
#: and the octree over the whole distance (one pixel at 1e6 m made plans 8-10 times slower).
DEFAULT_MAX_RANGE_M = 10.0
#: The depth (m) of a 16-bit millimetre file's "no return" code, 65535: a hole, whatever ``max_range`` is.
NO_RETURN_M = 65.535
#: Intrinsics giving a wider field of view than this (degrees, along either image axis) warn: tabletop depth
#: sensors see 45 to 90 degrees (the widest, the Azure Kinect's wide mode, 120); a focal length entered for
#: another image size or unit (150 px for 525 on a 640 x 480 Kinect frame: 130 degrees) spreads the points,
#: and a 6 x 10 cm box comes out 21 x 34 cm.
MAX_FIELD_OF_VIEW_DEG = 120.0


#: A cloud spanning more than this (m) read as centimetres is not a tabletop scene: its numbers are millimetres.
CENTIMETRE_MAX_EXTENT_M = 5.0


def unit_advice(value: float, extent: float | None = None) -> str:
    """What a distance ``value`` (in the file's numbers, taken as metres) probably is, and the fix.

    ``extent``: the cloud's size in the same numbers (the larger side of its bounding box), where known. A
    distance up to :data:`CENTIMETRE_LIMIT` reads as centimetres unless the extent, read so, would be wider than
    :data:`CENTIMETRE_MAX_EXTENT_M` (a millimetre cloud near the origin: 120 from it but 1000 across)."""
    as_cm = value <= CENTIMETRE_LIMIT and (extent is None or extent / 100 <= CENTIMETRE_MAX_EXTENT_M)
    if not as_cm:
        size = "" if extent is None else f", {extent / 1000:.2f} m across"
        return f"it looks like millimetres ({value / 1000:.2f} m as mm{size}). Pass metres (divide by 1000)"
    size = "" if extent is None else f", {extent / 100:.2f} m across"
    return f"it looks like centimetres ({value / 100:.2f} m as cm{size}). Pass metres (divide by 100)"


def _check_units(points: np.ndarray) -> None:
    """Refuse points whose median distance from the origin exceeds :data:`MILLIMETRE_SUSPICION_M`, with
    :func:`unit_advice` of that distance and the cloud's extent (the larger side of its 2nd to 98th percentile
    box)."""
    if len(points) == 0:
        return
    med = float(np.median(np.linalg.norm(points, axis=1)))
    if med > MILLIMETRE_SUSPICION_M:
        extent = float(np.max(np.percentile(points, 98, axis=0) - np.percentile(points, 2, axis=0)))
        raise ObservationError(
            f"points lie a median {med:.0f} m from the world origin and span {extent:.0f} m: {unit_advice(med, extent)}"
        )


#: More than this share of the points beyond ``max_range`` warns: a scene in another unit, or a wrong range.
FAR_WARNING_FRACTION = 0.1


def _warn_far(far: int, total: int, max_range: float | None) -> None:
    if total and far > FAR_WARNING_FRACTION * total:
        warnings.warn(
            ImplausibleInputWarning(
                f"{far} of {total} points ({far / total:.0%}) lie beyond max_range = {max_range:g} m from the camera "
                "and were dropped: check the unit of the numbers (centimetres?), or pass a larger max_range (None: "
                "no limit)"
            ),
            stacklevel=4,
        )


def _check_field_of_view(shape: tuple[int, int], K: np.ndarray, K_name: str) -> None:
    """Warn where ``K`` gives an image of ``shape`` (H, W) a field of view wider than
    :data:`MAX_FIELD_OF_VIEW_DEG`."""
    h, w = shape
    fov = np.degrees(2 * np.arctan2([w / 2, h / 2], [K[0, 0], K[1, 1]]))
    if fov.max() > MAX_FIELD_OF_VIEW_DEG:
        warnings.warn(
            ImplausibleInputWarning(
                f"{K_name} (fx {K[0, 0]:.0f}, fy {K[1, 1]:.0f} px) gives the {w} x {h} image a {fov[0]:.0f} x "
                f"{fov[1]:.0f} degree field of view, wider than {MAX_FIELD_OF_VIEW_DEG:.0f}: tabletop depth sensors "
                "see 45 to 90 degrees (a Kinect's fx is 525 px at 640 x 480), and a focal length too short makes "
                f"objects too large by the ratio of the true one to it. Check that {K_name} is in pixels and for "
                "this image size (scale fx, fy, cx, cy with the image)"
            ),
            stacklevel=3,
        )


#: The largest skew term ``K[0,1]`` taken (pixels; ignored: it moves a pixel less than its own size at the image's edge,
#: a calibration's rounding); a larger one is refused.
SKEW_TOLERANCE_PX = 1.0


def _check_K(K, name: str = "K") -> np.ndarray:
    try:
        K = np.asarray(K, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ObservationError(f"{name} must be a finite 3x3 pinhole matrix of numbers; got {K!r:.80}") from exc
    if K.shape != (3, 3) or not np.all(np.isfinite(K)):
        raise ObservationError(f"{name} must be a finite 3x3 pinhole matrix [[fx,0,cx],[0,fy,cy],[0,0,1]]")
    if K[0, 0] <= 0 or K[1, 1] <= 0 or not np.allclose(K[2], [0, 0, 1]):
        raise ObservationError(f"{name} must have positive focal lengths and last row [0, 0, 1]; got {K.tolist()}")
    if abs(K[1, 0]) > 1e-9 or abs(K[0, 1]) > SKEW_TOLERANCE_PX:
        raise ObservationError(
            f"{name} is not a zero-skew pinhole ({name}[0,1] = {K[0, 1]:g} px, {name}[1,0] = {K[1, 0]:g}): "
            "the projections assume a pinhole without skew, as depth sensors are; undistort and rectify the image "
            f"to a zero-skew K, or set {name}[0,1] = 0 where the skew is negligible"
        )
    return K


def _check_transform(T, name: str) -> np.ndarray:
    T = np.asarray(T, dtype=np.float64)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise ObservationError(f"{name} must be a finite 4x4 rigid transform (camera to world, metres)")
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-5) or np.linalg.det(R) < 0 or not np.allclose(T[3], [0, 0, 0, 1]):
        raise ObservationError(f"{name} must be a rigid transform: orthonormal rotation block, last row [0,0,0,1]")
    dist = float(np.linalg.norm(T[:3, 3]))
    if dist > MILLIMETRE_SUSPICION_M:
        raise ObservationError(
            f"{name} places the camera {dist:.0f} m from the origin: {unit_advice(dist)} in its translation"
        )
    return T


def _check_max_range(max_range) -> float | None:
    if max_range is None:
        return None
    if isinstance(max_range, bool) or not isinstance(max_range, int | float | np.number) or not max_range > 0:
        raise ObservationError(f"max_range must be a positive distance in metres or None (no limit); got {max_range!r}")
    return float(max_range)


def _check_mask(mask, shape: tuple[int, int]) -> np.ndarray:
    """The target mask as an ``(H, W)`` bool image on the depth image's grid (``shape``). Booleans are taken as they
    are, numbers only where every one is 0 or 1 (or 0 and 255 or 65535, an 8- or 16-bit mask image); a probability
    map or an instance-label image is refused with the fix, since casting it to bool would keep every non-zero
    pixel."""
    m = np.asarray(mask)
    if m.ndim == 3 and m.shape[2] == 1:
        m = m[:, :, 0]
    if m.dtype != bool:
        if not (np.issubdtype(m.dtype, np.integer) or np.issubdtype(m.dtype, np.floating)):
            raise ObservationError(f"mask must be a boolean (H, W) image; got dtype {m.dtype}")
        values = np.unique(m)
        if np.isin(values, (0, 1)).all():
            m = m == 1
        elif np.isin(values, (0, 255)).all():
            m = m == 255
        elif np.isin(values, (0, 65535)).all():  # a 16-bit mask image
            m = m == 65535
        else:
            shown = ", ".join(f"{v:g}" for v in values[:4]) + (", ..." if len(values) > 4 else "")
            raise ObservationError(
                f"mask holds {len(values)} distinct values ({shown}), not only 0 and 1: a probability map or an "
                "instance-label image cast to bool would keep every non-zero pixel; pass a boolean mask of the "
                "target, e.g. mask=probability > 0.5 or mask=labels == target_id"
            )
    if m.shape != shape:
        raise ObservationError(
            f"mask is {m.shape[::-1]} (W, H) but depth is {shape[::-1]}: the mask must be on the depth image's "
            "pixel grid"
        )
    return m


def _check_image_size(shape: tuple[int, int], K: np.ndarray, what: str, K_name: str) -> None:
    """The image (H, W) must fit the intrinsics: its principal point near the image centre, and the image
    not transposed (a (W, H) array against a K made for (H, W) is refused with the fix)."""
    h, w = shape
    cx, cy = K[0, 2], K[1, 2]

    def offset(width: float, height: float) -> float:  # how far the principal point is from the centre
        return max(abs(cx - (width - 1) / 2) / width, abs(cy - (height - 1) / 2) / height)

    if h != w and offset(w, h) > 0.1 and offset(h, w) < 0.05:
        raise ObservationError(
            f"{what} is {h} rows x {w} columns but {K_name}'s principal point ({cx:.1f}, {cy:.1f}) belongs to an "
            f"image of {h} columns x {w} rows: the image is transposed. Pass "
            f"{what + '.T' if what == 'depth' else f'np.swapaxes({what}, 0, 1)'} (an image is indexed "
            "[row v, column u], H rows by W columns)"
        )
    if not (0.25 * w <= cx <= 0.75 * w and 0.25 * h <= cy <= 0.75 * h):
        raise ObservationError(
            f"{what} is {w}x{h} pixels but {K_name}'s principal point ({cx:.1f}, {cy:.1f}) is not near its centre: "
            f"the image and the intrinsics do not match (resize one, or pass the intrinsics of this image)"
        )


def _first_of_each(points: np.ndarray) -> np.ndarray:
    """``(N,)`` bool: True at each row's first occurrence in ``points`` (``(N, 3)`` float64), False at its exact
    repeats. Rows are sorted by a hash of their bits (one stable argsort, not a lexicographic sort of three
    columns), and neighbours in that order compared in full, so two distinct rows are never merged."""
    bits = np.ascontiguousarray(points).view(np.uint64)
    key = bits[:, 0] * np.uint64(0x9E3779B97F4A7C15) ^ bits[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F) ^ bits[:, 2]
    order = np.argsort(key, kind="stable")
    ordered = points[order]
    repeat = np.all(ordered[1:] == ordered[:-1], axis=1)
    first = np.ones(len(points), dtype=bool)
    first[order[1:][repeat]] = False
    return first


def backproject(depth: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Depth image ``(H, W)`` (m) -> points ``(H*W, 3)`` in the camera frame (rows of pixels, u fastest)."""
    h, w = depth.shape
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    z = depth.reshape(-1)
    x = (u.reshape(-1) - K[0, 2]) / K[0, 0] * z
    y = (v.reshape(-1) - K[1, 2]) / K[1, 1] * z
    return np.stack([x, y, z], axis=1)


def project(points_camera: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Points ``(N, 3)`` in a camera frame -> pixel coordinates ``(N, 2)`` (u, v); z must be positive."""
    z = points_camera[:, 2]
    return np.stack([K[0, 0] * points_camera[:, 0] / z + K[0, 2], K[1, 1] * points_camera[:, 1] / z + K[1, 2]], 1)


@dataclass
class Observation:
    """A validated observation. Build it with :meth:`from_depth`, :meth:`from_points` or :meth:`load`."""

    points: np.ndarray  # (N, 3) world frame, metres
    transform_camera_to_world: np.ndarray  # depth camera pose (OpenCV convention)
    depth: np.ndarray | None = None  # (H, W) metres, 0 = no return
    K: np.ndarray | None = None  # depth camera intrinsics
    pixel_index: np.ndarray | None = None  # (N,) flat index of each point's depth pixel
    rgb: np.ndarray | None = None  # (h, w, 3) uint8, registered to the depth camera
    rgb_K: np.ndarray | None = None
    transform_rgb_camera_to_world: np.ndarray | None = None
    mask: np.ndarray | None = None  # (H, W) bool on the depth image: the target object's pixels
    dropped_invalid: int = 0  # sensor holes: NaN/inf rows, 0 or no-return depth pixels
    dropped_far: int = 0  # points beyond ``max_range`` from the camera
    dropped_duplicate: int = 0  # repeated rows of a point array (the same x, y, z): one of each is kept
    metadata: dict = field(default_factory=dict)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_depth(
        cls,
        depth,
        K,
        transform_camera_to_world,
        rgb=None,
        mask=None,
        rgb_K=None,
        transform_rgb_camera_to_world=None,
        max_range: float | None = DEFAULT_MAX_RANGE_M,
    ) -> Observation:
        """From a depth image (metres, z along the optical axis) + intrinsics + camera pose.

        ``rgb`` is registered by ``rgb_K`` and ``transform_rgb_camera_to_world`` (default: the depth camera's).
        Pixels with 0, NaN, inf or :data:`NO_RETURN_M` are sensor holes: dropped and counted in
        ``dropped_invalid``; pixels deeper than ``max_range`` (m, along the optical axis; None: no limit) are
        dropped and counted in ``dropped_far``.
        """
        raw = np.asarray(depth)
        if raw.dtype == bool or not (np.issubdtype(raw.dtype, np.integer) or np.issubdtype(raw.dtype, np.floating)):
            raise ObservationError(
                f"depth must be a numeric (H, W) image in metres; got dtype {raw.dtype} (a boolean or text array is "
                "no depth image: load files with Observation.load(path, ...))"
            )
        depth = raw.astype(np.float64)
        if depth.ndim != 2 or depth.size == 0:
            raise ObservationError(f"depth must be a 2-D image (H, W) in metres; got shape {depth.shape}")
        K = _check_K(K)
        _check_image_size(depth.shape, K, "depth", "K")
        T = _check_transform(transform_camera_to_world, "transform_camera_to_world")
        max_range = _check_max_range(max_range)
        _check_field_of_view(depth.shape, K, "K")
        finite = np.isfinite(depth) & (depth > 0) & (np.abs(depth - NO_RETURN_M) > 5e-7)
        invalid = int(depth.size - finite.sum())
        if finite.any() and np.median(depth[finite]) > MILLIMETRE_SUSPICION_M:
            med = float(np.median(depth[finite]))
            raise ObservationError(
                f"depth has median {med:.0f}: {unit_advice(med)}; files load with Observation.load(path, "
                "depth_unit='mm'), which converts"
            )
        if finite.any() and np.median(depth[finite]) < MIN_MEDIAN_DEPTH_M:
            med = float(np.median(depth[finite]))
            raise ObservationError(
                f"depth has median {med:.4g} m, closer to the camera than any depth sensor measures (at least "
                f"{MIN_MEDIAN_DEPTH_M} m): the numbers are probably metres divided by 1000 (a metre image loaded with "
                "depth_unit='mm'?); pass depth in metres (Observation.load(path, depth_unit='m'))"
            )
        if max_range is not None:
            _warn_far(int((finite & (depth > max_range)).sum()), int(finite.sum()), max_range)
            finite &= depth <= max_range
        idx = np.flatnonzero(finite.reshape(-1))
        pts_cam = backproject(np.where(finite, depth, 0.0), K)[idx]
        pts = pts_cam @ T[:3, :3].T + T[:3, 3]
        if mask is not None:
            mask = _check_mask(mask, depth.shape)
        obs = cls(
            points=pts,
            transform_camera_to_world=T,
            depth=np.where(finite, depth, 0.0),
            K=K,
            pixel_index=idx,
            mask=mask,
            dropped_invalid=invalid,
            dropped_far=int(depth.size - invalid - len(idx)),
        )
        obs._attach_rgb(rgb, rgb_K, transform_rgb_camera_to_world)
        obs._validate_points()
        return obs

    @classmethod
    def from_points(
        cls,
        points,
        transform_camera_to_world=None,
        rgb=None,
        rgb_K=None,
        transform_rgb_camera_to_world=None,
        max_range: float | None = DEFAULT_MAX_RANGE_M,
    ) -> Observation:
        """From an ``(N, 3)`` array in the world frame (m). NaN/inf are an error here (not sensor holes).

        ``transform_camera_to_world`` defaults to a camera at 1 m above the cloud's centre (its per-axis median)
        looking down. Points farther than ``max_range`` (m; None: no limit) from the camera are dropped and
        counted in ``dropped_far``. A row repeated exactly (the same x, y, z: clouds merged from one frame twice,
        a driver that pads its array with one point) is kept once, in its first place, and the others counted in
        ``dropped_duplicate``: copies are not evidence of surface, and a pile of them reads as an object.
        """
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ObservationError(f"points must be an (N, 3) array in metres; got shape {pts.shape}")
        if len(pts) == 0:
            raise ObservationError("points is empty: the observation needs at least one 3-D point")
        bad = ~np.all(np.isfinite(pts), axis=1)
        if bad.any():
            raise ObservationError(
                f"points has {int(bad.sum())} row(s) with NaN/inf (first at row {int(np.flatnonzero(bad)[0])}); "
                "remove them (e.g. points[np.isfinite(points).all(1)]) or build from a depth image, where holes "
                "are expected"
            )
        if transform_camera_to_world is None:
            T = np.eye(4)
            T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking down the world -z
            T[:3, 3] = np.median(pts, axis=0) + [0.0, 0.0, 1.0]
            if np.linalg.norm(T[:3, 3]) > MILLIMETRE_SUSPICION_M:
                T[:3, 3] = 0.0  # the millimetre check below names the real problem
        else:
            T = _check_transform(transform_camera_to_world, "transform_camera_to_world")
        max_range = _check_max_range(max_range)
        _check_units(pts)  # before the range: a cloud in other units lies beyond it
        near = np.ones(len(pts), bool) if max_range is None else np.linalg.norm(pts - T[:3, 3], axis=1) <= max_range
        far = int((~near).sum())
        _warn_far(far, len(pts), max_range)
        pts = pts[near]
        first = _first_of_each(pts)
        duplicate = int(len(pts) - first.sum())
        if duplicate:
            pts = pts[first]
        obs = cls(points=pts, transform_camera_to_world=T, dropped_far=far, dropped_duplicate=duplicate)
        obs._attach_rgb(rgb, rgb_K, transform_rgb_camera_to_world)
        obs._validate_points()
        return obs

    @classmethod
    def from_camera_points(cls, points_camera, transform_camera_to_world, **kwargs) -> Observation:
        """From an ``(N, 3)`` array in the **camera** frame (m; OpenCV axes), moved to the world frame by
        ``transform_camera_to_world`` (required). Other arguments as :meth:`from_points` (``max_range`` from
        the camera)."""
        if transform_camera_to_world is None:
            raise ObservationError(
                "points in the camera frame need transform_camera_to_world (the camera's pose in the world)"
            )
        T = _check_transform(transform_camera_to_world, "transform_camera_to_world")
        pts = np.asarray(points_camera, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ObservationError(f"points must be an (N, 3) array in metres; got shape {pts.shape}")
        origin = np.all(pts == 0.0, axis=1)  # a return at the frame's own origin is a hole some drivers write
        pts = pts[~origin]
        if origin.any() and len(pts) == 0:
            raise ObservationError("every point is at the camera's origin (0 0 0): the cloud holds only sensor holes")
        behind = int((pts[:, 2] <= 0).sum())  # NaN rows are refused by from_points below
        if len(pts) and behind > 0.5 * len(pts):
            warnings.warn(
                ImplausibleInputWarning(
                    f"{behind} of the {len(pts)} points have z <= 0 in the cloud's frame: in OpenCV's camera frame "
                    "(x right, y down, z forward) they lie behind the camera. A cloud in OpenGL's convention (y up, "
                    "looking along -z) needs its y and z negated (points * [1, -1, -1]); one in a body frame (ROS "
                    "camera_link, x forward) with that frame's pose is fine"
                ),
                stacklevel=2,
            )
        obs = cls.from_points(pts @ T[:3, :3].T + T[:3, 3], T, **kwargs)
        obs.dropped_invalid += int(origin.sum())
        obs.metadata.setdefault("file_frame", "camera")  # moved to the world by its pose
        return obs

    @classmethod
    def load(
        cls,
        path,
        K=None,
        transform_camera_to_world=None,
        frame: str | None = None,
        depth_unit: str | None = None,
        **kwargs,
    ) -> Observation:
        """From a file (see :mod:`grasp_opt.perception.io` for every form):

        * ``.ply`` / ``.pcd`` (metres): in the camera frame with ``transform_camera_to_world=T`` (moved to
          the world by T), or in the world frame with ``frame="world"``; with neither, refused;
        * ``.npz`` as written by :meth:`save`;
        * a depth image, ``.npy`` (float metres or integer millimetres, or say ``depth_unit``) or 16-bit
          ``.png`` (millimetres), with ``K`` and ``transform_camera_to_world``.

        ``K`` and ``transform_camera_to_world`` may be arrays or calibration files (``.npy``, ``.txt``,
        ``.json``: :func:`grasp_opt.perception.io.load_intrinsics`,
        :func:`grasp_opt.perception.io.load_transform_camera_to_world`).
        """
        if not isinstance(path, str | os.PathLike):
            raise ObservationError(f"path must be a file path (str or os.PathLike); got {type(path).__name__}")
        return load_observation(
            Path(path),
            K=K,
            transform_camera_to_world=transform_camera_to_world,
            frame=frame,
            depth_unit=depth_unit,
            **kwargs,
        )

    def save(self, path) -> Path:
        """Write to an ``.npz`` that :meth:`load` reads back (:func:`save_observation`)."""
        return save_observation(self, Path(path))

    # ------------------------------------------------------------------ validation and helpers
    def _attach_rgb(self, rgb, rgb_K, transform_rgb_camera_to_world) -> None:
        if rgb is None:
            return
        rgb = np.asarray(rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ObservationError(f"rgb must be an (H, W, 3) uint8 image; got shape {rgb.shape} {rgb.dtype}")
        if rgb_K is None:
            if self.K is None:
                raise ObservationError("rgb needs rgb_K (its intrinsics) when there is no depth image to share K")
            rgb_K = self.K
        rgb_K = _check_K(rgb_K, "rgb_K")
        _check_image_size(rgb.shape[:2], rgb_K, "rgb", "rgb_K")
        T = self.transform_camera_to_world if transform_rgb_camera_to_world is None else transform_rgb_camera_to_world
        self.rgb, self.rgb_K = rgb, rgb_K
        self.transform_rgb_camera_to_world = _check_transform(T, "transform_rgb_camera_to_world")

    def check(self) -> Observation:
        """Check the fields of an observation built or changed by hand (the constructors check their inputs; the
        planner calls this too): ``points`` a finite ``(N, 3)`` array in metres, ``transform_camera_to_world`` a
        rigid transform, a depth image with ``K``, a boolean ``mask`` on its grid, ``pixel_index`` one per point.
        Returns the observation; raises :class:`ObservationError` naming the field and the fix."""
        pts = self.points
        if not isinstance(pts, np.ndarray) or pts.ndim != 2 or pts.shape[1:] != (3,):
            shape = getattr(pts, "shape", type(pts).__name__)
            raise ObservationError(
                f"observation.points must be an (N, 3) numpy array in metres; got {shape}: build the observation "
                "with Observation.from_points / from_depth / load, which convert and check"
            )
        if not np.issubdtype(pts.dtype, np.floating) or not np.all(np.isfinite(pts)):
            raise ObservationError(
                "observation.points must be finite floats (no NaN or inf rows): build the observation with "
                "Observation.from_points / from_depth / load, which drop or refuse them"
            )
        if self.transform_camera_to_world is None:
            raise ObservationError("observation.transform_camera_to_world is None: the camera's 4x4 pose is needed")
        _check_transform(self.transform_camera_to_world, "observation.transform_camera_to_world")
        self._validate_points()
        if self.depth is not None:
            if self.K is None or self.pixel_index is None or len(self.pixel_index) != len(pts):
                raise ObservationError(
                    "observation.depth needs K and a pixel_index with one depth pixel per point: build it with "
                    "Observation.from_depth"
                )
            if self.mask is not None and (
                not isinstance(self.mask, np.ndarray) or self.mask.dtype != bool or self.mask.shape != self.depth.shape
            ):
                shape = getattr(self.mask, "shape", None)
                raise ObservationError(
                    f"observation.mask must be a boolean image of the depth image's shape {self.depth.shape}; got "
                    f"{shape}: pass the mask to Observation.from_depth (mask=...), which checks it"
                )
        elif self.mask is not None:
            raise ObservationError("observation.mask is set but the observation has no depth image to put it on")
        return self

    def _validate_points(self) -> None:
        if len(self.points) == 0:
            raise ObservationError(
                "the observation has no valid 3-D point (every depth pixel is a hole): check the depth units "
                "and max_range"
            )
        _check_units(self.points)
        if len(self.points) < MIN_CLOUD_POINTS:
            raise ObservationError(
                f"the observation holds {len(self.points)} valid point(s); at least {MIN_CLOUD_POINTS} are needed "
                "(MIN_CLOUD_POINTS) to find the support plane and compute features. Pass the whole sensor frame, "
                "not a crop of a few points, and check the depth units and max_range"
            )

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def point_mask(self) -> np.ndarray | None:
        """Per-point target mask ``(N,)`` (the mask at each point's pixel), or None without a mask."""
        if self.mask is None or self.pixel_index is None:
            return None
        return self.mask.reshape(-1)[self.pixel_index]

    @property
    def camera_position(self) -> np.ndarray:
        return self.transform_camera_to_world[:3, 3]

    def target_points(self) -> np.ndarray:
        """The points of the target mask, or every point without a mask."""
        m = self.point_mask
        return self.points if m is None or not m.any() else self.points[m]


def load_observation(
    path, K=None, transform_camera_to_world=None, frame: str | None = None, depth_unit: str | None = None, **kwargs
):
    """An :class:`~grasp_opt.Observation` from a file; see the module docstring for the forms and frames.

    ``K`` and ``transform_camera_to_world`` may be arrays or paths of calibration files
    (:func:`read_intrinsics`, :func:`read_camera_pose`). From files: a depth image must be the size the
    intrinsics file says (where it says one), a pose file whose frames contradict the intrinsics' camera frame
    is refused, and ``obs.metadata`` records the files, their forms and the frame names (``camera_frame``,
    ``world_frame``). ``frame`` (``"camera"`` or ``"world"``) says which frame a point file's coordinates are
    in; ``depth_unit`` (``"m"``/``"mm"``) the unit of a depth image's numbers.
    """
    path = Path(path)
    if not path.is_file():
        raise ObservationError(f"{path}: no such file")
    if frame not in (None, *FRAMES):
        raise ObservationError(f"frame must be 'camera' or 'world' (the frame of the file's points); got {frame!r}")
    K, k_file, transform_camera_to_world, t_file = calibration_inputs(K, transform_camera_to_world)
    suffix = path.suffix.lower()
    if suffix == ".npz":
        try:
            with np.load(path, allow_pickle=False) as z:
                d = {k: z[k] for k in z.files}
        except (ValueError, OSError, EOFError) as exc:
            raise ObservationError(f"{path}: could not read the .npz ({type(exc).__name__}: {exc})") from exc
        T = d.get("transform_camera_to_world")
        if T is None:
            T = transform_camera_to_world
        elif transform_camera_to_world is not None and not np.allclose(
            _check_transform(transform_camera_to_world, "transform_camera_to_world"), T, atol=1e-9
        ):
            raise ObservationError(
                f"{path}: the file holds its own transform_camera_to_world, and the one passed differs; pass none "
                "to use the file's, or re-save the observation with the new pose"
            )
        fields = {k: d[k] for k in ("rgb", "mask", "rgb_K", "transform_rgb_camera_to_world") if k in d}
        try:
            if "depth" in d and "K" in d:
                if T is None:
                    raise ObservationError(
                        ".npz holds depth and K but no transform_camera_to_world: pass the camera's pose, "
                        "Observation.load(path, transform_camera_to_world=T)"
                    )
                return Observation.from_depth(d["depth"], d["K"], T, **{**fields, **kwargs})
            if "points" not in d:
                raise ObservationError(".npz needs a 'points' array (N, 3) or 'depth' + 'K' arrays")
            # an .npz written by Observation.save holds world-frame points and the camera pose
            extra = {k: v for k, v in fields.items() if k != "mask"}  # a point observation has no pixel mask
            return Observation.from_points(d["points"], T, **{**extra, **kwargs})
        except ObservationError as exc:
            raise ObservationError(f"{path}: {exc}") from exc
    if suffix in (".ply", ".pcd"):
        pts = read_ply(path) if suffix == ".ply" else read_pcd(path)
        pts, dropped = drop_nan_rows(pts)  # PCD/PLY from sensors mark holes as NaN
        if len(pts) == 0:
            raise ObservationError(f"{path}: every point of the file is NaN/inf: the cloud holds no valid point")
        if frame is None and transform_camera_to_world is None:
            raise ObservationError(
                f"{path}: which frame are these points in? A PLY/PCD file does not say. Pass "
                "transform_camera_to_world=T (the camera's pose; the file is then in the camera frame and its "
                "points are moved to the world frame) or frame='world' (the file is already in the world frame)"
            )
        if frame == "camera" and transform_camera_to_world is None:
            raise ObservationError(
                f"{path}: frame='camera' needs transform_camera_to_world (the camera's 4x4 pose in the world) to "
                "move the points to the world frame"
            )
        try:
            if frame == "world":
                obs = Observation.from_points(pts, transform_camera_to_world, **kwargs)
            else:
                obs = Observation.from_camera_points(pts, transform_camera_to_world, **kwargs)
        except ObservationError as exc:
            raise ObservationError(f"{path}: {exc}") from exc
        obs.dropped_invalid += dropped  # from_camera_points counted the 0 0 0 rows
        obs.metadata["source"] = str(path)
        obs.metadata["file_frame"] = frame or "camera"
        note_calibration(obs, k_file, t_file)
        return obs
    if suffix in (".png", ".npy"):
        depth = load_depth(path, depth_unit)
        if K is None or transform_camera_to_world is None:
            raise ObservationError(
                f"{path}: a depth image needs K and transform_camera_to_world (arrays, or calibration files: "
                "Observation.load(path, K='K.txt', transform_camera_to_world='pose.json'))"
            )
        check_calibrated_size(depth.shape, k_file, path)
        try:
            obs = Observation.from_depth(depth, K, transform_camera_to_world, **kwargs)
        except ObservationError as exc:
            raise ObservationError(f"{path}: {exc}") from exc
        obs.metadata["source"] = str(path)
        note_calibration(obs, k_file, t_file)
        return obs
    raise ObservationError(
        f"{path}: unknown file type {suffix!r}; use .npz, .ply, .pcd, or depth as .npy or 16-bit .png"
    )


def save_observation(obs: Observation, path) -> Path:
    """Write ``obs`` to an ``.npz`` that :func:`load_observation` reads back: the camera pose and every image
    field (depth, K, rgb, rgb_K, transform_rgb_camera_to_world, mask) it holds, and the world-frame points only
    where it holds no depth image with its K (the loader makes the points from depth, K and pose, so the file
    holds them once)."""
    path = Path(path)
    arrays = {"transform_camera_to_world": obs.transform_camera_to_world}
    if obs.depth is None or obs.K is None:
        arrays["points"] = obs.points
    for name in ("depth", "K", "rgb", "rgb_K", "transform_rgb_camera_to_world", "mask"):
        v = getattr(obs, name)
        if v is not None:
            arrays[name] = v
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **arrays)
    return path
