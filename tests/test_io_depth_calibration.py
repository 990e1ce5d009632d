"""Depth images as .npy/.png and calibration files (intrinsics K, camera pose) in their common forms."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.io import load_depth, load_intrinsics, load_transform_camera_to_world
from sim.layout import look_at

K640 = np.array([[525.0, 0.0, 319.5], [0.0, 525.0, 239.5], [0.0, 0.0, 1.0]])  # a 640x480 (W x H) camera
CAM = look_at([0.9, 0.1, 0.8], [0.0, 0.0, 0.0])


def _depth_m(h=480, w=640):
    d = np.full((h, w), 1.1)
    d[:20] = 0.0  # holes
    return d


# ------------------------------------------------------------------------------------------- depth
def test_depth_npy_forms_and_units(tmp_path):
    d = _depth_m()
    np.save(tmp_path / "m.npy", d)
    np.save(tmp_path / "m1.npy", d[:, :, None].astype(np.float32))
    np.save(tmp_path / "mm.npy", (d * 1000).astype(np.uint16))
    np.save(tmp_path / "mm_float.npy", d * 1000)
    for name, unit in (("m.npy", None), ("m1.npy", None), ("mm.npy", None), ("mm.npy", "mm"), ("mm_float.npy", "mm")):
        got = load_depth(tmp_path / name, depth_unit=unit)
        assert got.shape == (480, 640) and got.dtype == np.float64
        np.testing.assert_allclose(got, d, atol=1e-6)
        obs = Observation.load(tmp_path / name, K=K640, transform_camera_to_world=CAM, depth_unit=unit)
        assert obs.dropped_invalid == 20 * 640
        np.testing.assert_allclose(((obs.points - CAM[:3, 3]) @ CAM[:3, :3])[:, 2], 1.1, atol=1e-6)
    with pytest.raises(ObservationError, match=r"mm_float\.npy: depth has median 1100: it looks like millimetres"):
        Observation.load(tmp_path / "mm_float.npy", K=K640, transform_camera_to_world=CAM)
    with pytest.raises(ObservationError, match=r"mm\.npy: an integer \(uint16\) depth image in metres"):
        load_depth(tmp_path / "mm.npy", depth_unit="m")
    with pytest.raises(ObservationError, match="depth_unit must be"):
        load_depth(tmp_path / "m.npy", depth_unit="cm")
    np.save(tmp_path / "rgb.npy", np.zeros((480, 640, 3)))
    with pytest.raises(ObservationError, match=r"rgb\.npy: depth must be an \(H, W\) or \(H, W, 1\) array"):
        load_depth(tmp_path / "rgb.npy")
    (tmp_path / "broken.npy").write_bytes(b"\x93NUMPY garbage")
    with pytest.raises(ObservationError, match=r"broken\.npy: could not read the depth image"):
        load_depth(tmp_path / "broken.npy")
    with pytest.raises(ObservationError, match=r"m\.npy: a depth image needs K and transform_camera_to_world"):
        Observation.load(tmp_path / "m.npy")


def test_depth_png_in_millimetres(tmp_path):
    Image.fromarray((_depth_m() * 1000).astype(np.uint16)).save(tmp_path / "d.png")
    np.testing.assert_allclose(load_depth(tmp_path / "d.png"), _depth_m(), atol=1e-9)


def test_transposed_depth_is_refused_with_the_fix(tmp_path):
    d = _depth_m()
    np.save(tmp_path / "t.npy", d.T.copy())  # 640 rows x 480 columns against a K for 640 wide x 480 high
    with pytest.raises(
        ObservationError, match=r"t\.npy: depth is 640 rows x 480 columns .* transposed\. Pass depth\.T"
    ):
        Observation.load(tmp_path / "t.npy", K=K640, transform_camera_to_world=CAM)
    with pytest.raises(ObservationError, match="transposed"):
        Observation.from_depth(d.T, K640, CAM)
    Observation.from_depth(d, K640, CAM)  # the right way round is accepted
    with pytest.raises(ObservationError, match=r"rgb is 640 rows x 480 columns .* np\.swapaxes\(rgb, 0, 1\)"):
        Observation.from_depth(d, K640, CAM, rgb=np.zeros((640, 480, 3), np.uint8))
    # an off-centre principal point (a real calibration: cx 12 px off) is not mistaken for a transposition
    K_off = K640.copy()
    K_off[0, 2], K_off[1, 2] = 331.0, 228.0
    Observation.from_depth(d, K_off, CAM)


# ------------------------------------------------------------------------------------------- intrinsics
def test_intrinsics_in_their_common_forms(tmp_path):
    np.save(tmp_path / "K.npy", K640)
    np.save(tmp_path / "K9.npy", K640.reshape(-1))
    np.savetxt(tmp_path / "K.txt", K640)
    (tmp_path / "K_comma.txt").write_text("525.0, 0, 319.5\n0, 525.0, 239.5\n0, 0, 1\n")
    forms = {
        "fx.json": {"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480},
        "K.json": {"K": K640.tolist()},
        "K_flat.json": {"K": K640.reshape(-1).tolist()},
        "intrinsics.json": {"intrinsics": {"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5}},
        "camera_matrix.json": {"camera_matrix": K640.tolist(), "dist_coeffs": [0, 0, 0, 0, 0]},
        # Open3D's PinholeCameraIntrinsic JSON: intrinsic_matrix is column-major
        "open3d.json": {"width": 640, "height": 480, "intrinsic_matrix": K640.T.reshape(-1).tolist()},
    }
    for name, content in forms.items():
        (tmp_path / name).write_text(json.dumps(content))
    for name in ["K.npy", "K9.npy", "K.txt", "K_comma.txt", *forms]:
        np.testing.assert_allclose(load_intrinsics(tmp_path / name), K640, err_msg=name)
    # K given as a path to Observation.load
    np.save(tmp_path / "d.npy", _depth_m())
    obs = Observation.load(tmp_path / "d.npy", K=tmp_path / "K.json", transform_camera_to_world=CAM)
    np.testing.assert_allclose(obs.K, K640)


def test_bad_intrinsics_files_name_the_file_and_the_fix(tmp_path):
    (tmp_path / "nokeys.json").write_text(json.dumps({"focal": 500}))
    (tmp_path / "partial.json").write_text(json.dumps({"fx": 500, "fy": 500, "cx": 320}))
    (tmp_path / "transposed.json").write_text(json.dumps({"K": K640.T.tolist()}))
    (tmp_path / "eight.txt").write_text("1 2 3 4 5 6 7 8\n")
    (tmp_path / "text.txt").write_text("fx = 525\n")
    (tmp_path / "broken.json").write_text("{fx: 525")
    (tmp_path / "K.yaml").write_text("fx: 525\n")
    cases = {
        "nokeys.json": r"nokeys\.json: no intrinsics found: the JSON needs fx, fy, cx, cy keys or a 'K'",
        "partial.json": r"partial\.json: intrinsics need all of fx, fy, cx, cy; missing \['cy'\]",
        "transposed.json": r"transposed\.json: K's last row must be \[0, 0, 1\].*transposed",
        "eight.txt": r"eight\.txt: intrinsics must be 9 numbers",
        "text.txt": r"text\.txt: could not parse the intrinsics file",
        "broken.json": r"broken\.json: could not parse the intrinsics file",
        "K.yaml": r"K\.yaml: intrinsics files must be \.npy, \.txt or \.json",
        "missing.txt": r"missing\.txt: no such intrinsics file",
    }
    for name, pattern in cases.items():
        with pytest.raises(ObservationError, match=pattern):
            load_intrinsics(tmp_path / name)


# ------------------------------------------------------------------------------------------- camera pose
def test_camera_pose_in_its_common_forms(tmp_path):
    np.save(tmp_path / "T.npy", CAM)
    np.savetxt(tmp_path / "T.txt", CAM)
    np.savetxt(tmp_path / "T34.txt", CAM[:3])
    inv = np.linalg.inv(CAM)
    forms = {
        "t.json": {"transform_camera_to_world": CAM.tolist()},
        "flat.json": {"camera_to_world": CAM.reshape(-1).tolist()},
        "pose.json": {"pose": CAM.tolist()},
        "w2c.json": {"transform_world_to_camera": inv.tolist()},
    }
    for name, content in forms.items():
        (tmp_path / name).write_text(json.dumps(content))
    for name in ["T.npy", "T.txt", "T34.txt", *forms]:
        np.testing.assert_allclose(load_transform_camera_to_world(tmp_path / name), CAM, atol=1e-12, err_msg=name)
    np.save(tmp_path / "d.npy", _depth_m())
    obs = Observation.load(tmp_path / "d.npy", K=K640, transform_camera_to_world=tmp_path / "w2c.json")
    np.testing.assert_allclose(obs.transform_camera_to_world, CAM, atol=1e-12)


def test_bad_pose_files_name_the_file_and_the_fix(tmp_path):
    (tmp_path / "extrinsic.json").write_text(json.dumps({"extrinsic": CAM.tolist()}))
    (tmp_path / "none.json").write_text(json.dumps({"R": np.eye(3).tolist()}))
    (tmp_path / "colmajor.json").write_text(json.dumps({"pose": CAM.T.tolist()}))
    np.savetxt(tmp_path / "nine.txt", np.eye(3))
    cases = {
        "extrinsic.json": r"extrinsic\.json: the key 'extrinsic' does not say which way.*transform_camera_to_world",
        "none.json": r"none\.json: no camera pose found",
        "colmajor.json": r"colmajor\.json: a 4x4 pose's last row must be \[0, 0, 0, 1\].*transposed",
        "nine.txt": r"nine\.txt: a camera pose must be 16 numbers \(4x4\) or 12 \(3x4\); got 9",
    }
    for name, pattern in cases.items():
        with pytest.raises(ObservationError, match=pattern):
            load_transform_camera_to_world(tmp_path / name)
    mm = CAM.copy()
    mm[:3, 3] *= 1000
    np.save(tmp_path / "mm.npy", mm)
    np.save(tmp_path / "d.npy", _depth_m())
    with pytest.raises(ObservationError, match=r"d\.npy: transform_camera_to_world .* millimetres.*divide by 1000"):
        Observation.load(tmp_path / "d.npy", K=K640, transform_camera_to_world=tmp_path / "mm.npy")
