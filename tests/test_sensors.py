"""The simulated SwissRanger-like depth camera: geometry, noise, dropouts, intrinsics round trips."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from grasp_opt.perception.observation import backproject, project
from sim.layout import look_at
from sim.sensors import DepthCameraConfig, capture_depth


def _wall_model(distance: float, rgba="0.8 0.8 0.8 1", tilt: float = 0.0):
    """A large box whose face passes through (distance, 0, 0), its normal turned about z by ``tilt`` rad."""
    q = [np.cos(tilt / 2), 0, 0, np.sin(tilt / 2)]
    c = np.array([distance, 0, 0]) + 0.05 * np.array([np.cos(tilt), np.sin(tilt), 0])
    xml = f"""<mujoco><worldbody><body pos="{c[0]} {c[1]} 0" quat="{q[0]} {q[1]} {q[2]} {q[3]}">
      <geom type="box" size="0.05 20 20" rgba="{rgba}"/></body></worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


CAM = look_at([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])


def test_a_plane_at_known_distance_gives_that_depth_and_the_fov_corners():
    cfg = DepthCameraConfig(noise_sigma=0.0)
    m, d = _wall_model(1.5)
    f = capture_depth(m, d, cfg, CAM, np.random.default_rng(0))
    assert f.depth.shape == (144, 176)
    np.testing.assert_allclose(f.depth, 1.5, atol=1e-9)
    K = cfg.K
    # the pixel edges of the image span exactly the configured field of view
    assert 2 * np.degrees(np.arctan((cfg.width / 2) / K[0, 0])) == pytest.approx(47.5)
    assert 2 * np.degrees(np.arctan((cfg.height / 2) / K[1, 1])) == pytest.approx(39.6)
    pts = backproject(f.depth, K).reshape(144, 176, 3)
    half_w = np.tan(np.radians(47.5) / 2) * 1.5 * (cfg.width - 1) / cfg.width
    np.testing.assert_allclose(pts[0, 0, 0], -half_w, atol=1e-9)
    np.testing.assert_allclose(pts[-1, -1, 0], half_w, atol=1e-9)


def test_noise_has_the_configured_sigma():
    m, d = _wall_model(1.0)
    for sigma in (0.02, 0.005):
        f = capture_depth(m, d, DepthCameraConfig(noise_sigma=sigma), CAM, np.random.default_rng(1))
        assert np.std(f.depth - 1.0) == pytest.approx(sigma, rel=0.03)
        assert abs(np.mean(f.depth - 1.0)) < 3 * sigma / np.sqrt(f.depth.size)


def test_dark_and_grazing_surfaces_drop_out():
    cfg = DepthCameraConfig(noise_sigma=0.0)
    m, d = _wall_model(1.0, rgba="0.05 0.05 0.05 1")
    f = capture_depth(m, d, cfg, CAM, np.random.default_rng(0))
    assert np.all(f.depth == 0) and f.dropped_dark == f.depth.size
    tilt = np.radians(70)  # rays meet this wall at 47 .. 93 degrees from its normal
    m, d = _wall_model(1.0, tilt=tilt)
    f = capture_depth(m, d, cfg, CAM, np.random.default_rng(0))
    K = cfg.K
    u, v = np.meshgrid(np.arange(cfg.width), np.arange(cfg.height))
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones(u.shape)], -1) @ CAM[:3, :3].T
    rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
    angle = np.degrees(np.arccos(np.abs(rays @ [np.cos(tilt), np.sin(tilt), 0.0])))
    assert np.all(f.depth[angle > 80.5] == 0) and np.all(f.depth[angle < 79.5] > 0)
    assert f.dropped_grazing > 1000
    m, d = _wall_model(1.0, tilt=np.radians(30))
    f = capture_depth(m, d, cfg, CAM, np.random.default_rng(0))
    assert f.dropped_grazing == 0 and np.all(f.depth > 0)
    m, d = _wall_model(9.0)  # beyond the 8 m range
    assert np.all(capture_depth(m, d, cfg, CAM, np.random.default_rng(0)).depth == 0)


def test_pixel_ray_round_trip():
    K = DepthCameraConfig().K
    rng = np.random.default_rng(2)
    depth = rng.uniform(0.5, 3.0, (144, 176))
    pts = backproject(depth, K)
    uv = project(pts, K)
    u, v = np.meshgrid(np.arange(176), np.arange(144))
    np.testing.assert_allclose(uv, np.c_[u.ravel(), v.ravel()], atol=1e-9)
