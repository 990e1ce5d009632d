"""The image filter bank's compiled resampling against SciPy's (grasp_opt.score.image_features)."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from grasp_opt.score.image_features import _zoom_linear, image_feature_maps, image_feature_names


def test_the_linear_zoom_equals_scipys_bit_for_bit():
    rng = np.random.default_rng(1)
    for _ in range(300):
        h, w = rng.integers(1, 60, 2)
        H, W = rng.integers(1, 200, 2)
        image = rng.normal(size=(h, w))
        zoom = (H / h, W / w)
        np.testing.assert_array_equal(_zoom_linear(image, zoom), ndimage.zoom(image, zoom, order=1, mode="nearest"))


def test_the_maps_have_one_plane_per_feature_on_the_base_grid():
    rgb = np.random.default_rng(2).integers(0, 256, (144, 176, 3), dtype=np.uint8)
    maps = image_feature_maps(rgb)
    assert maps.shape == (len(image_feature_names()), 131, 160) and np.isfinite(maps).all()
