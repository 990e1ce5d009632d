"""A camera pose for a cloud that has none: the support plane, found by RANSAC, as the world's floor.

:func:`pose_from_support` takes points in the camera frame (OpenCV axes: x right, y down, z forward; camera
at the origin) and returns a world frame fixed to the table under them:

- world +z is the plane's normal pointing towards the camera (the side the camera sees);
- the world origin is the point of the plane under the cloud's centre (the per-axis median of the points,
  projected along the normal onto the plane);
- world +x points from the scene towards the camera along the plane: the optical axis projected onto the
  plane, reversed (for a camera looking straight down, its axis within 1 degree of the normal: the image's
  down direction, camera +y, projected); +y completes a right-handed frame. The camera then stands at +x
  looking towards -x, as in the simulated scenes, so a robot placed at -x as in docs/placement.md stands
  opposite the camera.

The plane is the one holding the most points within ``distance_threshold_m`` over ``iterations`` planes
through 3 random points (a seeded generator, a fixed count: no wall clock), refit by least squares to its
inliers. It is refused where it holds too few points, or where too many lie behind it: a camera sees a
support with the scene on its own side, while a plane through an object's side (a cloud cropped to the
object alone) has the rest of the object behind it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.errors import ObservationError
from grasp_opt.perception.observation import MILLIMETRE_SUSPICION_M, MIN_CLOUD_POINTS, unit_advice

__all__ = ["SupportPose", "pose_from_support"]

#: The RANSAC hypotheses are scored on at most this many points (a seeded sample); the final plane's inliers
#: are counted over all of them.
SCORING_POINTS = 4000
#: A point farther than this many ``distance_threshold_m`` on the far side of a plane is behind it.
BEHIND_FACTOR = 2.0
#: A camera whose optical axis is within this angle of the plane's normal looks straight down: world x then
#: follows the image's down direction instead of the optical axis.
STRAIGHT_DOWN_DEG = 1.0


@dataclass(frozen=True, eq=False)
class SupportPose:
    """What :func:`pose_from_support` found.

    - ``transform_camera_to_world``: 4x4, metres; pass it to :meth:`Observation.from_camera_points` or as
      ``Observation.load(path, transform_camera_to_world=...)``;
    - ``normal_camera`` ``(3,)`` and ``offset_m``: the plane ``normal_camera . p + offset_m = 0`` in the
      camera frame, the unit normal pointing towards the camera (``offset_m`` > 0 is the camera's distance
      from the plane, m);
    - ``inlier_mask`` ``(N,)``: the points within ``distance_threshold_m`` of the plane (rows of the input;
      False for non-finite rows); ``n_inliers``, ``n_points`` (finite input points);
    - ``n_behind``: the points more than ``BEHIND_FACTOR * distance_threshold_m`` behind the plane;
    - ``residual_m``: the RMS distance of the inliers from the plane (m).
    """

    transform_camera_to_world: np.ndarray
    normal_camera: np.ndarray
    offset_m: float
    inlier_mask: np.ndarray
    n_inliers: int
    n_points: int
    n_behind: int
    residual_m: float

    @property
    def inlier_fraction(self) -> float:
        return self.n_inliers / self.n_points

    @property
    def camera_height_m(self) -> float:
        """The camera's distance above the plane (m)."""
        return self.offset_m


def pose_from_support(
    points_camera,
    *,
    distance_threshold_m: float = 0.01,
    iterations: int = 200,
    min_inlier_fraction: float = 0.2,
    max_behind_fraction: float = 0.25,
    seed: int = 0,
) -> SupportPose:
    """The camera pose in a world frame fixed to the cloud's support plane (see the module docstring).

    ``points_camera``: ``(N, 3)`` metres in the camera frame; non-finite rows (sensor holes) are skipped.
    ``distance_threshold_m``: a point this close to a plane is its inlier (about 2 to 3 times the sensor's depth
    noise at the table). ``iterations``: RANSAC hypotheses (a fixed count). ``min_inlier_fraction``: the
    plane must hold at least this share of the finite points. ``max_behind_fraction``: at most this share
    may lie more than ``BEHIND_FACTOR * distance_threshold_m`` behind the plane (on the far side from the
    camera; the floor seen beyond a table's edge counts). ``seed``: the generator's seed; the same seed gives
    the same pose.

    Raises :class:`ObservationError` for a malformed cloud (shape, fewer than ``MIN_CLOUD_POINTS`` finite
    points, coordinates that look like millimetres), bad settings, or where no plane holds
    ``min_inlier_fraction`` of the points, or where the best has more than ``max_behind_fraction`` behind
    it (its numbers in the message). A flat face of a box is a plane like a table: a cloud without its
    support may still give an object's face; keep the table in the cloud.
    """
    pts = np.asarray(points_camera, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ObservationError(f"points_camera must be an (N, 3) array in metres; got shape {pts.shape}")
    if not (np.isfinite(distance_threshold_m) and distance_threshold_m > 0):
        raise ObservationError(
            f"distance_threshold_m must be a positive distance in metres; got {distance_threshold_m}"
        )
    if not (isinstance(iterations, int | np.integer) and iterations >= 1):
        raise ObservationError(f"iterations must be an integer >= 1; got {iterations!r}")
    if not (0.0 < min_inlier_fraction <= 1.0):
        raise ObservationError(f"min_inlier_fraction must be in (0, 1]; got {min_inlier_fraction!r}")
    if not (0.0 <= max_behind_fraction <= 1.0):
        raise ObservationError(f"max_behind_fraction must be in [0, 1]; got {max_behind_fraction!r}")
    finite = np.all(np.isfinite(pts), axis=1)
    rows = np.flatnonzero(finite)
    p = pts[rows]
    if len(p) < MIN_CLOUD_POINTS:
        raise ObservationError(
            f"points_camera holds {len(p)} finite point(s); at least {MIN_CLOUD_POINTS} are needed to find a "
            "support plane"
        )
    med = float(np.median(np.linalg.norm(p, axis=1)))
    if med > MILLIMETRE_SUSPICION_M:
        raise ObservationError(f"points_camera lie a median {med:.0f} m from the camera: {unit_advice(med)}")

    rng = np.random.default_rng(seed)
    sample = p if len(p) <= SCORING_POINTS else p[rng.choice(len(p), SCORING_POINTS, replace=False)]
    triples = sample[rng.integers(0, len(sample), size=(iterations, 3))]
    normals = np.cross(triples[:, 1] - triples[:, 0], triples[:, 2] - triples[:, 0])
    norms = np.linalg.norm(normals, axis=1)
    ok = norms > 1e-12  # collinear or repeated points give no plane
    if not ok.any():
        raise ObservationError("points_camera are collinear: no plane passes through them")
    normals, anchors = normals[ok] / norms[ok, None], triples[ok, 0]
    offsets = -np.einsum("ij,ij->i", normals, anchors)
    counts = (np.abs(sample @ normals.T + offsets) <= distance_threshold_m).sum(axis=0)
    best = int(np.argmax(counts))  # the first of equal counts: deterministic
    normal, offset = normals[best], offsets[best]
    for _ in range(2):  # least-squares refit to the inliers of all points, twice
        inliers = np.abs(p @ normal + offset) <= distance_threshold_m
        if inliers.sum() < 3:
            break
        centre = p[inliers].mean(axis=0)
        normal = np.linalg.svd(p[inliers] - centre, full_matrices=False)[2][2]
        offset = -float(normal @ centre)
    distance = p @ normal + offset
    inliers = np.abs(distance) <= distance_threshold_m
    n_in = int(inliers.sum())
    if n_in < min_inlier_fraction * len(p):
        raise ObservationError(
            f"no support plane: the best plane holds {n_in} of {len(p)} points ({n_in / len(p):.0%}) within "
            f"{distance_threshold_m * 1000:.0f} mm, fewer than min_inlier_fraction = {min_inlier_fraction:.0%}. "
            "Keep some of the table around the object in the cloud, or raise distance_threshold_m for a noisy sensor"
        )
    if offset < 0:  # the normal points towards the camera (the origin): the camera is on its + side
        normal, offset, distance = -normal, -offset, -distance
    n_behind = int(np.count_nonzero(distance < -BEHIND_FACTOR * distance_threshold_m))
    if n_behind > max_behind_fraction * len(p):
        raise ObservationError(
            f"no support plane: the best plane holds {n_in} of {len(p)} points but has {n_behind} "
            f"({n_behind / len(p):.0%}) more than {BEHIND_FACTOR * distance_threshold_m * 1000:.0f} mm behind it, "
            f"more than max_behind_fraction = {max_behind_fraction:.0%}: a support has the scene on the camera's side, "
            "this plane cuts through it (an object's side, in a cloud without its table?). Keep some of the table "
            "around the object in the cloud; where the floor shows beyond the table, crop it or raise "
            "max_behind_fraction"
        )
    residual = float(np.sqrt(np.mean(distance[inliers] ** 2)))

    centre = np.median(p, axis=0)
    origin = centre - (normal @ centre + offset) * normal
    x = _along_plane(np.array([0.0, 0.0, -1.0]), normal)  # back along the optical axis
    if np.linalg.norm(x) < np.sin(np.radians(STRAIGHT_DOWN_DEG)):
        x = _along_plane(np.array([0.0, 1.0, 0.0]), normal)  # towards the image's bottom edge
    x /= np.linalg.norm(x)
    R_world_to_camera = np.column_stack([x, np.cross(normal, x), normal])  # world axes in camera coordinates
    T = np.eye(4)
    T[:3, :3] = R_world_to_camera.T
    T[:3, 3] = -R_world_to_camera.T @ origin
    mask = np.zeros(len(pts), dtype=bool)
    mask[rows[inliers]] = True
    return SupportPose(
        transform_camera_to_world=T,
        normal_camera=normal,
        offset_m=float(offset),
        inlier_mask=mask,
        n_inliers=n_in,
        n_points=len(p),
        n_behind=n_behind,
        residual_m=residual,
    )


def _along_plane(v: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """``v`` without its component along the unit ``normal``."""
    return v - (v @ normal) * normal
