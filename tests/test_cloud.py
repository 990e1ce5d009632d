"""Cloud preparation: depth denoising (noise down, silhouettes kept) and the support plane."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.cloud import denoised_points, masked_median_points, prepare_cloud, support_height
from sim.layout import look_at
from sim.sensors import DepthCameraConfig

K = DepthCameraConfig().K
DOWN = look_at([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], up=(1.0, 0.0, 0.0))  # looking straight down at z = 0


def test_median_denoising_cuts_the_noise_and_keeps_silhouettes():
    rng = np.random.default_rng(0)
    depth = np.full((144, 176), 1.0)
    depth[60:80, 80:100] = 0.9  # a 10 cm high box top seen from above
    noisy = depth + rng.normal(scale=0.02, size=depth.shape)
    obs = Observation.from_depth(noisy, K, DOWN)
    den = denoised_points(obs)
    assert den.shape == obs.points.shape
    table = (depth.reshape(-1) == 1.0)[obs.pixel_index]
    assert np.std(obs.points[table, 2]) == pytest.approx(0.02, rel=0.1)
    assert np.std(den[table, 2]) < 0.01
    box = ~table
    assert np.all(den[box, 2] > 0.02)  # no box pixel was pushed down to the table by its window


@pytest.mark.parametrize("size", [5, 9])
def test_the_masked_median_filters_a_targets_noise_without_pulling_its_silhouette_to_the_background(size):
    rng = np.random.default_rng(2)
    depth = np.full((144, 176), 1.0)
    depth[60:80, 80:100] = 0.97  # a 3 cm high box top seen from above: a jump the plain median does not keep
    noisy = depth + rng.normal(scale=0.02, size=depth.shape)
    mask = depth < 1.0
    obs = Observation.from_depth(noisy, K, DOWN, mask=mask)
    filtered = masked_median_points(obs, size)
    raw = obs.points[obs.point_mask]
    assert filtered.shape == raw.shape  # row-aligned with the mask's points
    rays = [
        (p - obs.camera_position) / np.linalg.norm(p - obs.camera_position, axis=1)[:, None] for p in (filtered, raw)
    ]
    np.testing.assert_allclose(rays[0], rays[1], atol=1e-9)  # each point moved along its own pixel's ray
    assert np.std(raw[:, 2]) == pytest.approx(0.02, rel=0.15)
    assert np.std(filtered[:, 2]) < (0.008 if size == 5 else 0.005)  # the wider window filters more
    assert np.all(filtered[:, 2] > 0.01)  # every box pixel stays on the box, its silhouette too
    plain = denoised_points(obs)[obs.point_mask]
    assert np.sum(plain[:, 2] < 0.01) > 10  # the plain median's windows at the silhouette read the table
    assert masked_median_points(Observation.from_depth(noisy, K, DOWN), size) is None  # no mask: nothing to filter by


@pytest.mark.parametrize("size", [4, 0, 2.5, "9"])
def test_the_masked_median_refuses_a_window_that_is_not_an_odd_pixel_count(size):
    obs = Observation.from_depth(np.full((144, 176), 1.0), K, DOWN, mask=np.ones((144, 176), dtype=bool))
    with pytest.raises(ObservationError, match="odd window side"):
        masked_median_points(obs, size)


def test_support_plane_found_despite_the_noise():
    rng = np.random.default_rng(1)
    table = np.c_[rng.uniform(-0.4, 0.4, (5000, 2)), rng.normal(0.02, 0.02, 5000)]
    obj = rng.uniform([-0.05, -0.05, 0.02], [0.05, 0.05, 0.32], (800, 3))
    assert support_height(np.vstack([table, obj])) == pytest.approx(0.02, abs=0.004)
    assert support_height(obj) is None  # no dominant plane in a tall box's points
    obs = Observation.from_points(np.vstack([table, obj]))
    prep = prepare_cloud(obs)
    assert prep.support_z == pytest.approx(0.02, abs=0.004)
    assert prep.index.points[:, 2].min() > prep.support_z + 0.015


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_the_compiled_median_depth_equals_numpys_nanmedian_of_the_windows(dtype):
    from grasp_opt.perception.cloud import _median_depth_numpy, median_depth

    rng = np.random.default_rng(7)
    for shape, holes in (((40, 53), 0.0), ((40, 53), 0.3), ((7, 5), 0.8), ((3, 3), 1.0)):
        depth = (0.5 + rng.random(shape)).astype(dtype)
        depth[rng.random(shape) < holes] = 0.0
        depth[0, 0] = depth[0, 1] if shape[1] > 1 else depth[0, 0]  # equal depths: ties in a window
        got, expected = median_depth(depth), _median_depth_numpy(depth)
        assert got.dtype == expected.dtype
        np.testing.assert_array_equal(got, expected)  # bit for bit, even counts (two middle values) included
