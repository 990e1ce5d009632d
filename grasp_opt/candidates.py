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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from grasp_opt.cloud import support_height
from grasp_opt.features import CloudIndex
from grasp_opt.image_features import image_feature_maps, sample_maps
from grasp_opt.model import LogisticModel
from grasp_opt.observation import Observation, project

__all__ = ["Candidates", "ImageTerm", "select_candidates"]

LOG_HALF = float(np.log(0.5))


class ImageTerm:
    """log P(y=1 | theta, I) at 3-D hand centres: the classifier where the centre projects into the image."""

    def __init__(self, obs: Observation, model: LogisticModel | None):
        self.has_image = obs.rgb is not None
        self.available = self.has_image and model is not None
        self.model = model
        if self.has_image:  # the maps also serve to label data for a classifier not trained yet
            self.maps = image_feature_maps(obs.rgb)
            self.T_world_to_rgb = np.linalg.inv(obs.transform_rgb_camera_to_world)
            self.K = obs.rgb_K
            self.shape = obs.rgb.shape[:2]

    def pixels(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """RGB pixel coordinates ``(N, 2)`` of world points and whether each lies in front, inside the image."""
        cam = points @ self.T_world_to_rgb[:3, :3].T + self.T_world_to_rgb[:3, 3]
        ok = cam[:, 2] > 1e-3
        uv = project(np.where(ok[:, None], cam, 1.0), self.K)
        h, w = self.shape
        ok &= (uv[:, 0] >= -0.5) & (uv[:, 0] <= w - 0.5) & (uv[:, 1] >= -0.5) & (uv[:, 1] <= h - 0.5)
        return uv, ok

    def features(self, points: np.ndarray) -> np.ndarray:
        """Image features ``(N, 51)`` at the pixels of world points; NaN rows for points outside the image."""
        uv, ok = self.pixels(points)
        out = sample_maps(self.maps, uv, self.shape)
        out[~ok] = np.nan
        return out

    def log_prob(self, points: np.ndarray) -> np.ndarray:
        """``(N,)``; uniform log 0.5 without image or classifier, and for points outside the image."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if not self.available:
            return np.full(len(points), LOG_HALF)
        uv, ok = self.pixels(points)
        out = np.full(len(points), LOG_HALF)
        if ok.any():
            out[ok] = self.model.log_prob(sample_maps(self.maps, uv[ok], self.shape))
        return out


@dataclass
class Candidates:
    points: np.ndarray  # (K, 3) world
    normals: np.ndarray  # (K, 3) unit, towards the camera
    log_p_image: np.ndarray  # (K,)
    source: str  # "image" or "cloud"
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
    obs: Observation,
    index: CloudIndex,
    image: ImageTerm,
    k: int,
    rng: np.random.Generator,
    nms_radius: float = 0.025,
    max_pool: int = 4000,
    points: np.ndarray | None = None,
    support_z: float | None = None,
) -> Candidates:
    """The ``k`` candidate hand centres (see the module docstring). ``points``: denoised points aligned
    with ``obs.points`` (default: the raw ones); ``support_z``: the support height (default: found here)."""
    points = obs.points if points is None else points
    mask = obs.point_mask
    if mask is not None and not mask.any():  # the target was given but the sensor saw none of it
        empty = np.zeros((0, 3))
        return Candidates(empty, empty, np.zeros(0), "none", np.zeros((0, 3, 3)))
    pool = points if mask is None else points[mask]
    h = support_height(points) if support_z is None else support_z
    if h is not None:  # leave out the support and the objects' bottom rim (a hand centre there hits the table)
        above = pool[:, 2] > h + 0.015
        if above.sum() >= k:
            pool = pool[above]
    if len(pool) > max_pool:
        pool = pool[rng.choice(len(pool), max_pool, replace=False)]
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
        source = "image"
        log_p = scores[idx]
    else:
        idx = _farthest_points(pool, k, rng)
        source = "cloud"
        log_p = np.full(len(idx), LOG_HALF)
    pts = pool[idx]
    normals, covs = _local_shape(index, pts, obs.camera_position, pool)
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
