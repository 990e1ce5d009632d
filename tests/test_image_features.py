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


def test_each_version_s_names_begin_with_the_previous_one_s_and_unknown_versions_are_refused():
    import pytest

    from grasp_opt.score.image_features import IMAGE_FEATURE_VERSION, IMAGE_FEATURE_VERSIONS

    v1, v2 = (image_feature_names(v) for v in IMAGE_FEATURE_VERSIONS)
    assert len(v1) == 51 and v2[:51] == v1 and len(v2) == 66 and image_feature_names() == v2
    assert IMAGE_FEATURE_VERSION == IMAGE_FEATURE_VERSIONS[-1]
    with pytest.raises(ValueError, match="unknown image feature version"):
        image_feature_names("filterbank-v0")


def test_context_maps_say_where_a_pixel_lies_in_the_object():
    """On a bright square on a dark background: the foreground maps are high inside the square and low on the
    background, the edge distance is 0 on the square's border and grows towards its centre; a blank image
    (no edges) gives finite maps."""
    from grasp_opt.score.image_features import BASE_WIDTH

    rgb = np.full((120, BASE_WIDTH, 3), 40, np.uint8)
    rgb[40:80, 60:100] = 220
    maps = dict(zip(image_feature_names(), image_feature_maps(rgb), strict=True))
    assert maps["fg_g2"][60, 80] > 0.9 and maps["fg_g2"][10, 10] < 0.05
    assert maps["fg_cs2_8"][60, 80] > 0 > maps["fg_cs2_8"][60, 55]
    d = maps["edge_dist_p95"]
    assert d[60, 80] > d[60, 70] > d[60, 61] and d[60, 60] < 0.7
    blank = image_feature_maps(np.full((120, BASE_WIDTH, 3), 90, np.uint8))
    assert np.isfinite(blank).all()
