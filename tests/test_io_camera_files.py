"""Camera files of the common tools, read by content: autolab_core .intr/.tf (GQ-CNN's real ones), ROS
CameraInfo and camera_calibration YAML/JSON, OpenCV FileStorage YAML, Open3D JSON; their errors name the
file, the field and the fix."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.io import _parse_yaml, load_intrinsics, read_camera_pose, read_intrinsics

REAL = Path(__file__).resolve().parent / "data" / "real"
GQCNN = REAL / "gqcnn"
K640 = np.array([[525.0, 0.0, 319.5], [0.0, 525.0, 239.5], [0.0, 0.0, 1.0]])  # 640 wide x 480 high

CAMERA_CALIBRATION_YAML = """\
image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [525.0, 0.0, 319.5,
         0.0, 525.0, 239.5,   # a comment inside the flow
         0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [525.0, 0, 319.5, 0, 0, 525.0, 239.5, 0, 0, 0, 1, 0]
"""

# the same, as PyYAML's safe_dump writes it (block sequences at the key's indentation)
CAMERA_CALIBRATION_BLOCK_YAML = (
    "camera_matrix:\n  cols: 3\n  data:\n"
    + "".join(f"  - {v}\n" for v in K640.reshape(-1))
    + "  rows: 3\ncamera_name: 'rgb camera'\nimage_height: 480\nimage_width: 640\n"
)

ROS1_CAMERA_INFO_YAML = """\
header:
  seq: 12
  stamp:
    secs: 1500000000
    nsecs: 123
  frame_id: "camera_rgb_optical_frame"
height: 480
width: 640
distortion_model: "plumb_bob"
D: [0.0, 0.0, 0.0, 0.0, 0.0]
K: [525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0]
R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
P: [525.0, 0.0, 319.5, 0.0, 0.0, 525.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
binning_x: 0
binning_y: 0
roi:
  x_offset: 0
  y_offset: 0
  height: 0
  width: 0
  do_rectify: False
---
header:
  frame_id: "a second message, not read"
""".replace(":\n", ": \n")  # rostopic echo leaves a space after a bare key

ROS2_CAMERA_INFO_YAML = (
    "header:\n  stamp:\n    sec: 1700000000\n    nanosec: 5\n  frame_id: camera_color_optical_frame\n"
    "height: 480\nwidth: 640\ndistortion_model: plumb_bob\nd:\n"
    + "- 0.0\n" * 5
    + "k:\n"
    + "".join(f"- {v}\n" for v in K640.reshape(-1))
    + "binning_x: 0\nbinning_y: 0\nroi:\n  x_offset: 0\n  y_offset: 0\n  height: 0\n  width: 0\n"
    "  do_rectify: false\n---\n"
)

OPENCV_YAML = """\
%YAML:1.0
---
calibration_time: "Thu Sep 23 23:42:14 2021"
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.2500000000000000e+02, 0., 3.1950000000000000e+02, 0.,
       5.2500000000000000e+02, 2.3950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
avg_reprojection_error: 3.2784999033477080e-01
"""


def _write(folder: Path, name: str, content) -> Path:
    path = folder / name
    path.write_text(content if isinstance(content, str) else json.dumps(content))
    return path


def _tf_text(from_frame: str, to_frame: str, T: np.ndarray) -> str:
    """An autolab_core RigidTransform.save file: frames, translation, rotation rows (%f)."""
    rows = [T[:3, 3], *T[:3, :3]]
    return f"{from_frame}\n{to_frame}\n" + "".join(" ".join(f"{v:f}" for v in row) + "\n" for row in rows)


def _looking_down(height_m: float = 1.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = [0.1, -0.2, height_m]
    return T


# ------------------------------------------------------------------------------------------- autolab_core
def test_gqcnn_intr_and_tf_as_shipped():
    intr = read_intrinsics(GQCNN / "primesense.intr")
    np.testing.assert_array_equal(intr.K, K640)
    assert (intr.width_px, intr.height_px, intr.frame) == (640, 480, "primesense_overhead")
    assert intr.format == "autolab_core .intr" and intr.size_fields == ("_width", "_height")
    pose = read_camera_pose(GQCNN / "primesense.tf")
    assert (pose.from_frame, pose.to_frame, pose.format) == ("primesense_overhead", "world", "autolab_core .tf")
    T = pose.transform_camera_to_world
    np.testing.assert_allclose(T[:3, 3], [0.214280, 0.004186, 0.872913])  # line 3: the translation
    np.testing.assert_allclose(T[0, :3], [0.021188, -0.975273, 0.219984], atol=2e-6)  # line 4: rotation row 0
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)  # re-orthonormalised
    # the direction: camera to world, so the optical axis (camera z) points down in the world
    assert T[2, 2] < -0.9


def test_gqcnn_frame_loads_at_its_calibrated_size_and_reports_frames(tmp_path):
    obs = Observation.load(
        GQCNN / "depth_0.png", K=GQCNN / "primesense.intr", transform_camera_to_world=GQCNN / "primesense.tf"
    )
    assert obs.n_points == 640 * 480
    assert abs(float(np.median(obs.points[:, 2])) - 0.160) < 0.003  # the table top, 16 cm above the world origin
    assert obs.metadata["camera_frame"] == "primesense_overhead" and obs.metadata["world_frame"] == "world"
    assert obs.metadata["intrinsics_format"] == "autolab_core .intr"
    small = np.full((240, 320), 0.7)
    np.save(tmp_path / "half.npy", small)
    expected = (
        r"half\.npy: the depth image is 320 x 240 pixels \(W x H\) but primesense\.intr was calibrated for 640 x 480 "
        r"\(fields _width, _height\): a resized"
    )
    with pytest.raises(ObservationError, match=expected):
        Observation.load(tmp_path / "half.npy", K=GQCNN / "primesense.intr", transform_camera_to_world=np.eye(4))
    np.save(tmp_path / "transposed.npy", np.full((640, 480), 0.7))
    with pytest.raises(ObservationError, match=r"transposed\.npy: .*it is transposed: pass depth\.T"):
        Observation.load(tmp_path / "transposed.npy", K=GQCNN / "primesense.intr", transform_camera_to_world=np.eye(4))


def test_autolab_files_are_read_by_content_not_extension(tmp_path):
    intr = shutil.copy(GQCNN / "primesense.intr", tmp_path / "camera.json")
    tf = shutil.copy(GQCNN / "primesense.tf", tmp_path / "camera_pose")
    assert read_intrinsics(intr).format == "autolab_core .intr"
    assert read_camera_pose(tf).format == "autolab_core .tf"
    with pytest.raises(
        ObservationError,
        match=r"camera_pose: this is an autolab_core rigid transform .* pass it as "
        "transform_camera_to_world",
    ):
        read_intrinsics(tf)
    with pytest.raises(ObservationError, match=r"camera\.json: this is an intrinsics file .*pass it as K"):
        read_camera_pose(intr)


def test_tf_direction_moves_camera_points_to_the_world(tmp_path):
    T = _looking_down(0.8)
    path = _write(tmp_path, "cam_to_world.tf", _tf_text("cam", "world", T))
    depth = np.full((480, 640), 0.8)  # the floor, 0.8 m below the camera
    obs = Observation.load(_save(tmp_path, depth), K=K640, transform_camera_to_world=path)
    np.testing.assert_allclose(obs.points[:, 2], 0.0, atol=1e-6)
    np.testing.assert_allclose(obs.camera_position, [0.1, -0.2, 0.8])


def _save(folder: Path, depth: np.ndarray) -> Path:
    np.save(folder / "depth.npy", depth)
    return folder / "depth.npy"


def test_tf_from_the_world_and_other_bad_tf_files_are_refused(tmp_path):
    T = _looking_down()
    inverse = np.linalg.inv(T)
    cases = {
        "world_to_cam.tf": (
            _tf_text("world", "cam", inverse),
            r"world_to_cam\.tf: this transform maps 'world' \(from_frame, line 1\) to 'cam' \(to_frame, line 2\): "
            r"it is the world-to-camera transform.*inverse\(\)\.save",
        ),
        "similarity.tf": (
            "cam\nworld\n1.0\n0 0 1\n1 0 0\n0 1 0\n0 0 1\n",
            r"similarity\.tf: this is an autolab_core SimilarityTransform",
        ),
        "sheared.tf": ("cam\nworld\n0 0 1\n1 0.2 0\n0 1 0\n0 0 1\n", r"sheared\.tf: the rotation \(lines 4-6\) is not"),
    }
    for name, (text, pattern) in cases.items():
        with pytest.raises(ObservationError, match=pattern):
            read_camera_pose(_write(tmp_path, name, text))
    # autolab_core's default from_frame 'unassigned' names no frame
    assert read_camera_pose(_write(tmp_path, "unnamed.tf", _tf_text("unassigned", "world", T))).from_frame is None


def test_pose_and_intrinsics_frames_must_agree(tmp_path):
    intr = {"_fx": 525.0, "_fy": 525.0, "_cx": 319.5, "_cy": 239.5, "_skew": 0.0, "_height": 480, "_width": 640,
            "_K": 0, "_frame": "kinect"}  # fmt: skip
    k_path = _write(tmp_path, "kinect.intr", intr)
    depth = _save(tmp_path, np.full((480, 640), 1.0))
    T = _looking_down()
    other = _write(tmp_path, "other.tf", _tf_text("realsense", "world", T))
    expected = (
        r"other\.tf: this transform maps 'realsense' to 'world', but the intrinsics kinect\.intr are of the camera "
        r"frame 'kinect': the pose is of another camera"
    )
    with pytest.raises(ObservationError, match=expected):
        Observation.load(depth, K=k_path, transform_camera_to_world=other)
    turned = _write(tmp_path, "turned.tf", _tf_text("table", "kinect", np.linalg.inv(T)))
    with pytest.raises(ObservationError, match=r"turned\.tf: .*it maps the world into the camera, the inverse"):
        Observation.load(depth, K=k_path, transform_camera_to_world=turned)
    good = _write(tmp_path, "good.tf", _tf_text("kinect", "table", T))
    obs = Observation.load(depth, K=k_path, transform_camera_to_world=good)
    assert obs.metadata["world_frame"] == "table"


def test_bad_intr_files_name_the_field(tmp_path):
    cases = {
        "partial.intr": (
            {"_fx": 525.0, "_fy": 525.0, "_frame": "cam"},
            r"partial\.intr: an autolab_core \.intr file "
            r"needs _fx, _fy, _cx, _cy; missing \['_cx', '_cy'\]",
        ),
        "text.intr": ({"_fx": "wide", "_fy": 1, "_cx": 1, "_cy": 1}, r"text\.intr: field _fx must be a number"),
        "size.intr": (
            {"_fx": 5, "_fy": 5, "_cx": 3, "_cy": 2, "_width": 6.5, "_height": 4},
            r"size\.intr: field _width must be the image size in whole pixels",
        ),
        "nan.intr": (  # Python's json writes NaN and Infinity
            {"_fx": 5, "_fy": 5, "_cx": 3, "_cy": 2, "_width": float("nan"), "_height": 4},
            r"nan\.intr: field _width must be the image size in whole pixels; got nan",
        ),
        "inf.intr": (
            {"_fx": 5, "_fy": 5, "_cx": 3, "_cy": 2, "_width": 6, "_height": float("inf")},
            r"inf\.intr: field _height must be the image size in whole pixels; got inf",
        ),
    }
    for name, (content, pattern) in cases.items():
        with pytest.raises(ObservationError, match=pattern):
            read_intrinsics(_write(tmp_path, name, content))
    # autolab_core writes None for an unknown size: nothing to check
    content = {"_fx": 5, "_fy": 5, "_cx": 3, "_cy": 2, "_skew": 0, "_height": None, "_width": None}
    unsized = read_intrinsics(_write(tmp_path, "unsized.intr", content))
    assert unsized.width_px is None and unsized.frame is None


# ------------------------------------------------------------------------------------------- ROS, OpenCV, Open3D
@pytest.mark.parametrize(
    ("text", "fmt", "frame"),
    [
        (CAMERA_CALIBRATION_YAML, "ROS camera_calibration YAML", None),
        (CAMERA_CALIBRATION_BLOCK_YAML, "ROS camera_calibration YAML", None),
        (ROS1_CAMERA_INFO_YAML, "ROS 1 CameraInfo YAML", "camera_rgb_optical_frame"),
        (ROS2_CAMERA_INFO_YAML, "ROS 2 CameraInfo YAML", "camera_color_optical_frame"),
        (OPENCV_YAML, "OpenCV FileStorage YAML", None),
    ],
    ids=["camera_calibration", "camera_calibration_block", "ros1_camera_info", "ros2_camera_info", "opencv"],
)
def test_yaml_calibration_files(tmp_path, text, fmt, frame):
    for name in ("camera.yaml", "camera_info.txt"):  # by content: the extension does not matter
        got = read_intrinsics(_write(tmp_path, name, text))
        np.testing.assert_allclose(got.K, K640)
        assert (got.width_px, got.height_px, got.format, got.frame) == (640, 480, fmt, frame)
    obs = Observation.load(
        _save(tmp_path, np.full((480, 640), 1.0)), K=tmp_path / "camera.yaml", transform_camera_to_world=np.eye(4)
    )
    assert obs.metadata["intrinsics_format"] == fmt
    with pytest.raises(ObservationError, match=r"was calibrated for 640 x 480"):
        Observation.load(
            _save(tmp_path, np.full((240, 320), 1.0)), K=tmp_path / "camera.yaml", transform_camera_to_world=np.eye(4)
        )


def test_the_yaml_subset_reads_what_pyyaml_reads():
    yaml = pytest.importorskip("yaml")
    for text in (CAMERA_CALIBRATION_YAML, CAMERA_CALIBRATION_BLOCK_YAML, ROS1_CAMERA_INFO_YAML, ROS2_CAMERA_INFO_YAML):
        assert _parse_yaml(text) == next(yaml.safe_load_all(text))


def test_camera_info_and_open3d_json(tmp_path):
    camera_info = {
        "header": {"seq": 0, "stamp": {"secs": 0, "nsecs": 0}, "frame_id": "cam_optical"}, "height": 480,
        "width": 640, "distortion_model": "plumb_bob", "D": [0.0] * 5, "K": K640.reshape(-1).tolist(),
        "R": np.eye(3).reshape(-1).tolist(), "P": np.c_[K640, np.zeros(3)].reshape(-1).tolist(),
        "binning_x": 0, "binning_y": 0, "roi": {"x_offset": 0, "y_offset": 0, "height": 0, "width": 0},
    }  # fmt: skip
    got = read_intrinsics(_write(tmp_path, "info.json", camera_info))
    assert (got.format, got.frame, got.width_px) == ("ROS 1 CameraInfo JSON", "cam_optical", 640)
    ros2 = {k.lower() if len(k) == 1 else k: v for k, v in camera_info.items()}
    assert read_intrinsics(_write(tmp_path, "info2.json", ros2)).format == "ROS 2 CameraInfo JSON"
    open3d = {"width": 640, "height": 480, "intrinsic_matrix": K640.T.reshape(-1).tolist()}  # column-major
    got = read_intrinsics(_write(tmp_path, "o3d.json", open3d))
    np.testing.assert_allclose(got.K, K640)
    assert (got.format, got.width_px, got.height_px) == ("Open3D PinholeCameraIntrinsic", 640, 480)
    # Open3D PinholeCameraParameters: the intrinsic nested, the extrinsic (world to camera) column-major
    T = _looking_down()
    params = {"class_name": "PinholeCameraParameters", "version_major": 1, "version_minor": 0,
              "extrinsic": np.linalg.inv(T).T.reshape(-1).tolist(), "intrinsic": open3d}  # fmt: skip
    path = _write(tmp_path, "params.json", params)
    np.testing.assert_allclose(read_intrinsics(path).K, K640)
    pose = read_camera_pose(path)
    assert pose.format == "Open3D PinholeCameraParameters"
    np.testing.assert_allclose(pose.transform_camera_to_world, T, atol=1e-12)


def test_bad_ros_files_name_the_field_and_the_fix(tmp_path):
    binned = ROS1_CAMERA_INFO_YAML.replace("binning_x: 0", "binning_x: 2")
    roi = ROS1_CAMERA_INFO_YAML.replace("  width: 0\n", "  width: 320\n")
    wrong_shape = CAMERA_CALIBRATION_YAML.replace("  cols: 3\n  data: [525", "  cols: 4\n  data: [525")
    cases = {
        "binned.yaml": (binned, r"binned\.yaml: binning_x is 2: the image is binned.*Divide fx, fy, cx, cy"),
        "roi.yaml": (roi, r"roi\.yaml: roi is a 320 x 0 crop.*subtract roi\.x_offset"),
        "shape.yaml": (wrong_shape, r"shape\.yaml: field camera_matrix must be a 3x3 matrix \(rows: 3, cols: 3\)"),
        "short.yaml": ("K: [1, 2, 3]\nwidth: 640\nheight: 480\n", r"short\.yaml: intrinsics \(field K\) must be 9"),
        "tabs.yaml": ("camera_matrix:\n\trows: 3\n", r"tabs\.yaml: could not parse .*line 2: tab indentation"),
        "open.yaml": ("K: [1, 2,\n  3\n", r"open\.yaml: could not parse .*line 1: a '\[' or '\{' is never closed"),
        "nothing.yaml": ("fx: 525\nfy: 525\n", r"nothing\.yaml: intrinsics files must be .* this YAML has neither"),
    }
    for name, (text, pattern) in cases.items():
        with pytest.raises(ObservationError, match=pattern):
            read_intrinsics(_write(tmp_path, name, text))
    with pytest.raises(ObservationError, match=r"camera_info\.yaml: this is an intrinsics file .*pass it as K"):
        read_camera_pose(_write(tmp_path, "camera_info.yaml", ROS1_CAMERA_INFO_YAML))
    with pytest.raises(
        ObservationError,
        match=r"pose\.yaml: camera pose files must be numbers .* YAML is read for "
        "intrinsics only",
    ):
        read_camera_pose(_write(tmp_path, "pose.yaml", "pose: [1, 0, 0, 0]\n"))


def test_pose_keys_with_two_frames_and_no_direction_are_refused(tmp_path):
    T = _looking_down()
    for key in ("T_camera_world", "T_world_camera", "T_cam_world"):
        path = _write(tmp_path, f"{key}.json", {key: T.tolist()})
        with pytest.raises(ObservationError, match=rf"the key '{key}' names two frames but not which way it maps"):
            read_camera_pose(path)


def test_a_combined_camera_json_gives_both(tmp_path):
    """A file holding both K and the pose (as many datasets write) serves as either."""
    T = _looking_down()
    path = _write(tmp_path, "camera.json", {"K": K640.tolist(), "transform_camera_to_world": T.tolist()})
    np.testing.assert_allclose(load_intrinsics(path), K640)
    np.testing.assert_allclose(read_camera_pose(path).transform_camera_to_world, T)


def test_a_calibration_file_with_a_byte_order_mark_is_read(tmp_path):
    path = tmp_path / "K.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps({"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5}).encode())
    assert read_intrinsics(path).K[0, 0] == 525.0


def test_a_pose_file_whose_block_is_not_a_rotation_is_refused_and_a_rounded_one_made_exact(tmp_path):
    T = np.eye(4)
    T[:3, :3] = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    T[:3, 3] = [0.1, -0.2, 0.9]
    scaled = T.copy()
    scaled[:3, :3] *= 1000.0  # a similarity (scale 1000): was inverted as if rigid, then refused without the file
    with pytest.raises(ObservationError, match=r"scaled\.json: the pose's 3x3 block is not a rotation .*similarity"):
        read_camera_pose(_write(tmp_path, "scaled.json", {"transform_world_to_camera": scaled.tolist()}))
    mirrored = T.copy()
    mirrored[:3, 0] *= -1.0
    with pytest.raises(ObservationError, match=r"mirrored\.txt: .* det -1\.000.*mirrored frame"):
        read_camera_pose(_write(tmp_path, "mirrored.txt", " ".join(map(str, mirrored.ravel()))))
    rounded = np.round(T @ _rotation_z(0.3), 5)  # five decimals: R R^T about 1e-5 off I
    pose = read_camera_pose(_write(tmp_path, "rounded.txt", " ".join(map(str, rounded.ravel()))))
    R = pose.transform_camera_to_world[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(pose.transform_camera_to_world, rounded, atol=1e-4)


def _rotation_z(angle: float) -> np.ndarray:
    T = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    T[:2, :2] = [[c, -s], [s, c]]
    return T
