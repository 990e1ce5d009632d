"""Observation: constructors, files, and every bad input of docs/bad_inputs.md."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.io import write_ply
from sim.layout import look_at
from sim.sensors import DepthCameraConfig

K = DepthCameraConfig().K
CAM = look_at([1.0, 0.0, 0.6], [0.0, 0.0, 0.0])


def _depth(value=1.0):
    d = np.full((144, 176), value)
    d[0, :10] = 0.0
    d[1, :5] = np.nan
    return d


def test_from_depth_points_in_world_frame_and_holes_counted():
    obs = Observation.from_depth(_depth(), K, CAM)
    assert obs.n_points == 144 * 176 - 15 and obs.dropped_invalid == 15
    # the pixel at the principal point lies 1 m along the optical axis
    centre = np.argmin(np.linalg.norm(obs.points - (CAM[:3, 3] + CAM[:3, 2]), axis=1))
    np.testing.assert_allclose(obs.points[centre], CAM[:3, 3] + CAM[:3, 2], atol=0.01)
    cam_frame = (obs.points - CAM[:3, 3]) @ CAM[:3, :3]
    np.testing.assert_allclose(cam_frame[:, 2], 1.0)


def test_bad_inputs_name_the_input_and_the_fix():
    with pytest.raises(ObservationError, match="empty"):
        Observation.from_points(np.zeros((0, 3)))
    pts = np.random.default_rng(0).normal(size=(100, 3))
    pts[5, 1] = np.nan
    with pytest.raises(ObservationError, match=r"points has 1 row.*NaN"):
        Observation.from_points(pts)
    with pytest.raises(ObservationError, match="millimetres"):
        Observation.from_points(np.random.default_rng(0).uniform(200, 900, (100, 3)))
    with pytest.raises(ObservationError, match="millimetres"):
        Observation.from_depth(_depth(850.0), K, CAM)
    with pytest.raises(ObservationError, match="mask"):
        Observation.from_depth(_depth(), K, CAM, mask=np.ones((10, 10), bool))
    with pytest.raises(ObservationError, match="do not match"):
        Observation.from_depth(np.ones((480, 640)), K, CAM)
    with pytest.raises(ObservationError, match="rgb"):
        Observation.from_depth(_depth(), K, CAM, rgb=np.zeros((10, 10), np.uint8))
    with pytest.raises(ObservationError, match="transform_camera_to_world"):
        Observation.from_depth(_depth(), K, np.eye(3))
    with pytest.raises(ObservationError, match="no valid 3-D point"):
        Observation.from_depth(np.zeros((144, 176)), K, CAM)
    with pytest.raises(ObservationError, match="points must be"):
        Observation.from_points(np.zeros((10, 2)))


def test_mask_selects_target_points():
    mask = np.zeros((144, 176), bool)
    mask[50:60, 70:80] = True
    obs = Observation.from_depth(_depth(), K, CAM, mask=mask)
    assert obs.point_mask.sum() == 100 and len(obs.target_points()) == 100


def test_depth_a_thousand_times_too_small_is_refused_with_the_unit():
    with pytest.raises(ObservationError, match=r"depth has median 0\.001 m, closer to the camera .*depth_unit='m'"):
        Observation.from_depth(_depth() / 1000, K, CAM)  # metre numbers loaded as millimetres


def test_a_depth_or_K_that_is_not_numbers_is_refused_by_name():
    with pytest.raises(ObservationError, match="depth must be a numeric .* got dtype bool"):
        Observation.from_depth(np.ones((144, 176), bool), K, CAM)  # was read as 1 m everywhere
    with pytest.raises(ObservationError, match="depth must be a numeric"):
        Observation.from_depth(np.full((144, 176), "1.0"), K, CAM)
    with pytest.raises(ObservationError, match="K must be a finite 3x3 pinhole matrix of numbers"):
        Observation.from_depth(_depth(), [["a"] * 3] * 3, CAM)


def test_a_skewed_K_is_refused_and_a_rounding_skew_is_taken():
    skewed = K.copy()
    skewed[0, 1] = 25.0  # the projections have no skew term: its points would be off by centimetres
    with pytest.raises(ObservationError, match=r"K is not a zero-skew pinhole \(K\[0,1\] = 25 px"):
        Observation.from_depth(_depth(), skewed, CAM)
    rounding = K.copy()
    rounding[0, 1] = 0.8  # pixels: a calibration's rounding, under a pixel's size at the image's edge
    assert Observation.from_depth(_depth(), rounding, CAM).n_points > 0


def test_a_mask_of_numbers_is_taken_only_where_it_is_zero_or_one():
    target = np.zeros((144, 176), bool)
    target[50:60, 70:80] = True
    ok_masks = (target.astype(np.uint8), target * 255, target.astype(np.uint16) * 65535, target.astype(np.float32))
    for ok in (*ok_masks, target[:, :, None]):
        assert Observation.from_depth(_depth(), K, CAM, mask=ok).point_mask.sum() == 100
    probability = np.where(target, 0.95, 0.02)  # a segmentation network's output, not a mask
    labels = np.where(target, 2, 0)
    labels[:, :30] = 1  # an instance-label image: which id is the target?
    for bad in (probability, labels, np.full(target.shape, np.nan)):
        with pytest.raises(ObservationError, match=r"mask holds .* distinct values .*mask=probability > 0\.5"):
            Observation.from_depth(_depth(), K, CAM, mask=bad)
    with pytest.raises(ObservationError, match="mask must be a boolean"):
        Observation.from_depth(_depth(), K, CAM, mask=np.full(target.shape, "x"))


def test_an_npz_takes_the_callers_pose_where_it_has_none_and_passes_the_options_on(tmp_path):
    np.savez(tmp_path / "d.npz", depth=_depth(), K=K)  # depth and K, no pose
    with pytest.raises(ObservationError, match=r"d\.npz: \.npz holds depth and K but no transform_camera_to_world"):
        Observation.load(tmp_path / "d.npz")
    obs = Observation.load(tmp_path / "d.npz", transform_camera_to_world=CAM)
    np.testing.assert_allclose(obs.transform_camera_to_world, CAM)
    from grasp_opt import ImplausibleInputWarning

    no_point = pytest.raises(ObservationError, match=r"d\.npz: the observation has no valid 3-D point .*max_range")
    with pytest.warns(ImplausibleInputWarning, match="beyond max_range = 0.5 m"), no_point:
        Observation.load(tmp_path / "d.npz", transform_camera_to_world=CAM, max_range=0.5)  # the option applies
    saved = obs.save(tmp_path / "s.npz")
    other = CAM.copy()
    other[0, 3] += 0.1
    with pytest.raises(ObservationError, match=r"s\.npz: the file holds its own transform_camera_to_world"):
        Observation.load(saved, transform_camera_to_world=other)
    with pytest.raises(TypeError):
        Observation.load(saved, bogus=1)  # an unknown option is not dropped in silence


def test_a_depth_observation_round_trips_through_npz_without_its_points(tmp_path):
    mask = np.zeros((144, 176), bool)
    mask[50:60, 70:80] = True
    rgb = np.random.default_rng(2).integers(0, 255, (144, 176, 3), dtype=np.uint8)
    obs = Observation.from_depth(_depth(), K, CAM, rgb=rgb, mask=mask)
    path = obs.save(tmp_path / "d.npz")
    with np.load(path) as z:
        assert "points" not in z.files and {"depth", "K", "rgb", "mask", "transform_camera_to_world"} <= set(z.files)
    back = Observation.load(path)
    np.testing.assert_array_equal(back.points, obs.points)
    np.testing.assert_array_equal(back.point_mask, obs.point_mask)
    np.testing.assert_array_equal(back.rgb, obs.rgb)


def test_files_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.5, 0.5, (500, 3))
    obs = Observation.from_points(pts)
    np.testing.assert_allclose(Observation.load(obs.save(tmp_path / "o.npz")).points, pts)
    for binary in (True, False):
        write_ply(pts, tmp_path / "c.ply", binary=binary)
        np.testing.assert_allclose(Observation.load(tmp_path / "c.ply", frame="world").points, pts, atol=1e-6)
    header = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    body = f"WIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\n"
    (tmp_path / "a.pcd").write_text(header + body + "DATA ascii\n" + "\n".join(" ".join(map(str, p)) for p in pts))
    np.testing.assert_allclose(Observation.load(tmp_path / "a.pcd", frame="world").points, pts, atol=1e-6)
    nan_pts = np.vstack([pts, [np.nan, np.nan, np.nan]]).astype("<f4")
    (tmp_path / "b.pcd").write_bytes(
        (header + body.replace(str(len(pts)), str(len(nan_pts))) + "DATA binary\n").encode() + nan_pts.tobytes()
    )
    b = Observation.load(tmp_path / "b.pcd", frame="world")
    assert b.n_points == len(pts) and b.dropped_invalid == 1
    depth_mm = (_depth(0.9) * 1000).astype(np.float64)
    depth_mm[~np.isfinite(depth_mm)] = 0
    Image.fromarray(depth_mm.astype(np.uint16)).save(tmp_path / "d.png")
    d = Observation.load(tmp_path / "d.png", K=K, transform_camera_to_world=CAM)
    assert d.dropped_invalid == 15
    np.testing.assert_allclose(((d.points - CAM[:3, 3]) @ CAM[:3, :3])[:, 2], 0.9)
    Image.fromarray(np.zeros((144, 176), np.uint8)).save(tmp_path / "e.png")
    with pytest.raises(ObservationError, match="16-bit"):
        Observation.load(tmp_path / "e.png", K=K, transform_camera_to_world=CAM)
    with pytest.raises(ObservationError, match="needs K"):
        Observation.load(tmp_path / "d.png")
    with pytest.raises(ObservationError, match="unknown file type"):
        Observation.load(tmp_path / "o.npz.txt") if (tmp_path / "o.npz.txt").write_text("x") else None


def test_tiny_clouds_are_refused_with_the_minimum():
    from grasp_opt.perception.observation import MIN_CLOUD_POINTS

    for n in (1, 3, MIN_CLOUD_POINTS - 1):
        with pytest.raises(ObservationError, match=rf"holds {n} valid point\(s\); at least {MIN_CLOUD_POINTS}"):
            Observation.from_points(np.random.default_rng(n).uniform(-0.2, 0.2, (n, 3)))
    Observation.from_points(np.random.default_rng(0).uniform(-0.2, 0.2, (MIN_CLOUD_POINTS, 3)))
    few = np.zeros((144, 176))
    few[70:72, 80:82] = 1.0  # 4 valid pixels
    with pytest.raises(ObservationError, match=r"holds 4 valid point"):
        Observation.from_depth(few, K, CAM)


def test_unit_advice_follows_the_magnitude():
    rng = np.random.default_rng(0)
    scene_m = np.c_[rng.uniform(0.3, 0.9, (500, 2)), rng.uniform(0.0, 0.3, 500)]  # a tabletop near the robot
    Observation.from_points(scene_m)
    with pytest.raises(ObservationError, match=r"centimetres .*divide by 100\)"):
        Observation.from_points(scene_m * 100)
    with pytest.raises(ObservationError, match=r"millimetres .*divide by 1000\)"):
        Observation.from_points(scene_m * 1000)
    with pytest.raises(ObservationError, match=r"depth has median 110: it looks like centimetres .*divide by 100"):
        Observation.from_depth(_depth(1.1) * 100, K, CAM)
    with pytest.raises(ObservationError, match=r"depth has median 1100: it looks like millimetres"):
        Observation.from_depth(_depth(1.1) * 1000, K, CAM)


def test_camera_frame_points():
    pts_cam = np.c_[np.random.default_rng(0).uniform(-0.2, 0.2, (300, 2)), np.full(300, 1.0)]
    obs = Observation.from_camera_points(pts_cam, CAM)
    np.testing.assert_allclose(obs.points, pts_cam @ CAM[:3, :3].T + CAM[:3, 3])
    with pytest.raises(ObservationError, match="camera frame need transform_camera_to_world"):
        Observation.from_camera_points(pts_cam, None)


def test_a_path_like_object_is_a_path(tmp_path):
    class Where:  # any os.PathLike, e.g. pytest's tmpdir
        def __fspath__(self):
            return str(tmp_path / "o.npz")

    Observation.from_depth(_depth(), K, CAM).save(tmp_path / "o.npz")
    assert Observation.load(Where()).n_points > 0
