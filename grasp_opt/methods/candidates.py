"""Candidate hand centres: the image classifier's few high-probability points, back-projected to 3-D.

With an RGB image and an image classifier: every cloud point (the target mask's points when a mask is
given) is projected into the registered RGB image; the classifier's P(y=1 | I) at its pixel ranks it; a
greedy non-maximum suppression in 3-D keeps the top ``k`` points at least ``nms_radius`` apart.

Without an RGB image (or without a classifier) the image term is uniform, P = 0.5 everywhere, and the
candidates come from the cloud alone: ``k`` points spread over the pool by farthest-point sampling.

The pool leaves out the support surface: the dominant horizontal plane of the cloud (z up in the world
frame; found from a histogram of point heights) and everything within 1.5 cm above it, unless fewer than
``k`` points would remain. Each candidate carries the local surface normal (PCA of its 3 cm neighbourhood), oriented
towards the depth camera, and the covariance of the pool's points within 6 cm (the sampler uses it).

No valid 3-D point in the target mask (a dark surface returns no depth): the candidates come from what is
still known (:func:`mask_proposals`), so that every visible target gets a proposal:

- ``"mask_rays"``: the camera rays of the mask's pixels meet the support plane (``support_z``) in the
  target's "shadow"; its near edge (seen from the camera) is the target's foot, its width across the view
  the target's width. The target is taken as deep as it is wide (at most as deep as the shadow), so its
  centre stands half a width behind the foot; the mask's rays cross the vertical plane through that centre
  (facing the camera) inside the target's silhouette, above the support band: those crossings are the pool.
- ``"mask_ring"``: without a support plane (or with no ray meeting it), the mask's rays at the median depth
  of the valid pixels around the mask (a ring of up to 3 pixels; the surfaces the target stands among).

The pool is then ranked by the image classifier (``"mask_rays+image"``, ``"mask_ring+image"``) or spread by
farthest-point sampling, as above; normals point to the camera, and each covariance is the pool's silhouette
within 6 cm plus the assumed depth extent along the view (so that the sampler closes across the least extent).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from grasp_opt.perception.cloud import SUPPORT_BAND_M, CloudIndex, PreparedCloud
from grasp_opt.score.image_term import LOG_HALF, ImageTerm

__all__ = ["Candidates", "MaskProposal", "mask_proposals", "select_candidates"]


@dataclass
class Candidates:
    points: np.ndarray  # (K, 3) world
    normals: np.ndarray  # (K, 3) unit, towards the camera
    log_p_image: np.ndarray  # (K,)
    source: str  # "image", "cloud"; without valid target depth "mask_rays", "mask_ring" (+"+image"); "none"
    covariances: np.ndarray | None = None  # (K, 3, 3) local extent of the target around each candidate


def _local_shape(
    index: CloudIndex, points: np.ndarray, camera: np.ndarray, pool: np.ndarray, radius: float = 0.03
) -> tuple[np.ndarray, np.ndarray]:
    """Per candidate: the surface normal (PCA of the 3 cm neighbourhood, towards the camera) and the
    covariance ``(3, 3)`` of the pool's points within 6 cm (the local extent of the target)."""
    normals, covs = np.empty_like(points), np.zeros((len(points), 3, 3))
    pool_tree = cKDTree(pool)
    for i, p in enumerate(points):
        nb = index.points[index.tree.query_ball_point(p, radius)]
        if len(nb) < 3:
            n = camera - p
        else:
            w, v = np.linalg.eigh(np.cov((nb - nb.mean(0)).T))
            n = v[:, 0]
        if n @ (camera - p) < 0:
            n = -n
        normals[i] = n / max(np.linalg.norm(n), 1e-12)
        wide = pool[pool_tree.query_ball_point(p, 2 * radius)]
        if len(wide) >= 3:
            covs[i] = np.cov((wide - wide.mean(0)).T)
    return normals, covs


def select_candidates(
    cloud: PreparedCloud,
    image: ImageTerm,
    k: int,
    rng: np.random.Generator,
    nms_radius: float = 0.025,
    max_pool: int = 4000,
) -> Candidates:
    """The ``k`` candidate hand centres (see the module docstring) on a prepared cloud."""
    pool = cloud.target_points
    if len(pool) == 0:  # the target was given but the sensor returned no depth on it (dark, grazing)
        return _from_mask(cloud, image, k, rng, nms_radius, max_pool)
    h = cloud.support_z
    if h is not None:  # leave out the support and the objects' bottom rim (a hand centre there hits the table)
        above = pool[:, 2] > h + 0.015
        if above.sum() >= k:
            pool = pool[above]
    if len(pool) > max_pool:
        pool = pool[rng.choice(len(pool), max_pool, replace=False)]
    idx, log_p = _pick(pool, image, k, rng, nms_radius)
    pts = pool[idx]
    normals, covs = _local_shape(cloud.index, pts, cloud.camera_position, pool)
    return Candidates(pts, normals, log_p, "image" if image.available else "cloud", covs)


def _pick(
    pool: np.ndarray, image: ImageTerm, k: int, rng: np.random.Generator, nms_radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the ``k`` chosen pool points and their log P(y=1 | I): the classifier's best points at
    least ``nms_radius`` apart, or farthest-point sampling with the uniform image term."""
    if image.available:
        scores = image.log_prob(pool)
        order = np.argsort(-scores, kind="stable")
        chosen: list[int] = []
        for i in order:
            if all(np.sum((pool[i] - pool[j]) ** 2) >= nms_radius**2 for j in chosen):
                chosen.append(int(i))
                if len(chosen) == k:
                    break
        idx = np.array(chosen, dtype=int)
        return idx, scores[idx]
    idx = _farthest_points(pool, k, rng)
    return idx, np.full(len(idx), LOG_HALF)


@dataclass
class MaskProposal:
    """Where a target without valid depth may be: ``pool`` ``(N, 3)`` world points inside its estimated
    extent, ``view`` the unit horizontal direction (world) from the camera towards it, ``depth_m`` its
    assumed extent along ``view`` (m), ``source`` how it was found (``"mask_rays"`` or ``"mask_ring"``)."""

    pool: np.ndarray
    view: np.ndarray
    depth_m: float
    source: str


def mask_proposals(
    cloud: PreparedCloud, ring_px: int = 3, min_depth_m: float = 0.02, max_depth_m: float = 0.25
) -> MaskProposal | None:
    """Estimate where the target is from its mask alone (see the module docstring); None when nothing is
    known (no mask, an empty mask, no depth image or intrinsics, and neither a support plane the rays meet
    nor valid pixels around the mask)."""
    obs = cloud.observation
    if obs.mask is None or obs.K is None or obs.depth is None or not obs.mask.any():
        return None
    K, T = obs.K, obs.transform_camera_to_world
    v, u = np.nonzero(obs.mask)
    rays_cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones(len(u))], axis=1)
    rays = rays_cam @ T[:3, :3].T  # world directions, scaled so that camera z = 1 at length 1
    origin = T[:3, 3]
    h = cloud.support_z
    if h is not None and np.count_nonzero(rays[:, 2] < -1e-6) >= 3:
        down = rays[:, 2] < -1e-6
        hits = origin + ((h - origin[2]) / rays[down, 2])[:, None] * rays[down]  # on the support plane
        view = hits[:, :2].mean(0) - origin[:2]
        view = np.array([*(view / max(np.linalg.norm(view), 1e-9)), 0.0])
        side = np.array([-view[1], view[0], 0.0])
        along, across = (hits - origin) @ view, (hits - origin) @ side
        foot = np.percentile(along, 5)  # the shadow's near edge: the target's foot
        width = np.percentile(across, 95) - np.percentile(across, 5)
        shadow = np.percentile(along, 95) - foot
        depth = float(np.clip(min(width, shadow), min_depth_m, max_depth_m))
        centre = foot + depth / 2  # the vertical plane (facing the camera) through the target's centre
        denom = rays @ view
        ok = denom > 1e-6
        t = centre / np.where(ok, denom, 1.0)  # along the view from the camera, as ``along``
        pool = origin + t[:, None] * rays
        pool = pool[ok & (t > 0) & (pool[:, 2] > h + SUPPORT_BAND_M)]
        if len(pool):
            return MaskProposal(pool, view, depth, "mask_rays")
    ring = ndimage.binary_dilation(obs.mask, iterations=ring_px) & ~obs.mask & (obs.depth > 0)
    if not ring.any():
        return None
    z = float(np.median(obs.depth[ring]))
    pool = origin + z * rays
    if h is not None:
        pool = pool[pool[:, 2] > h + SUPPORT_BAND_M]
    if not len(pool):
        return None
    view = pool[:, :2].mean(0) - origin[:2]
    view = np.array([*(view / max(np.linalg.norm(view), 1e-9)), 0.0])
    return MaskProposal(pool, view, min_depth_m, "mask_ring")


def _from_mask(
    cloud: PreparedCloud, image: ImageTerm, k: int, rng: np.random.Generator, nms_radius: float, max_pool: int
) -> Candidates:
    """Candidates for a target whose mask holds no valid 3-D point (:func:`mask_proposals`)."""
    prop = mask_proposals(cloud)
    if prop is None:  # nothing known about where the target is
        empty = np.zeros((0, 3))
        return Candidates(empty, empty, np.zeros(0), "none", np.zeros((0, 3, 3)))
    pool = prop.pool
    if len(pool) > max_pool:
        pool = pool[rng.choice(len(pool), max_pool, replace=False)]
    idx, log_p = _pick(pool, image, k, rng, nms_radius)
    pts = pool[idx]
    normals = cloud.camera_position - pts  # facing the camera: the side the sensor saw
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    covs = np.zeros((len(pts), 3, 3))
    tree = cKDTree(pool)
    for i, p in enumerate(pts):
        wide = pool[tree.query_ball_point(p, 0.06)]
        if len(wide) >= 3:
            covs[i] = np.cov((wide - wide.mean(0)).T)
        covs[i] += (prop.depth_m**2 / 12.0) * np.outer(prop.view, prop.view)  # the assumed extent along the view
    source = prop.source + ("+image" if image.available else "")
    return Candidates(pts, normals, log_p, source, covs)


def _farthest_points(points: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    k = min(k, len(points))
    chosen = [int(rng.integers(len(points)))]
    d = np.sum((points - points[chosen[0]]) ** 2, axis=1)
    for _ in range(k - 1):
        i = int(np.argmax(d))
        chosen.append(i)
        d = np.minimum(d, np.sum((points - points[i]) ** 2, axis=1))
    return np.array(chosen, dtype=int)
