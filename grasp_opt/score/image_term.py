"""The image term log P(y=1 | theta, I) (docs/math.md): the image classifier where the hand centre
projects into the registered RGB image; uniform (log 0.5) without an image or a classifier."""

from __future__ import annotations

import numpy as np

from grasp_opt.perception.observation import Observation, project
from grasp_opt.score.image_features import image_feature_maps, sample_maps
from grasp_opt.score.model import LogisticModel

__all__ = ["LOG_HALF", "ImageTerm"]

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
        """Image features ``(N, F)`` of the current version
        (:func:`~grasp_opt.score.image_features.image_feature_names`) at the pixels of world points; NaN rows for
        points outside the image."""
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
            X = sample_maps(self.maps, uv[ok], self.shape)
            out[ok] = self.model.log_prob(X[:, : len(self.model.feature_names)])  # its version's leading columns
        return out
