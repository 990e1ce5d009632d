"""Point files (PLY, PCD ascii/binary/binary_compressed): frames, the LZF codec, and parse errors naming the file."""

from __future__ import annotations

import struct
import warnings

import numpy as np
import pytest

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.io import lzf_compress, lzf_decompress, read_pcd, write_pcd, write_ply
from sim.layout import look_at

CAM = look_at([0.8, 0.0, 0.7], [0.0, 0.0, 0.0])  # camera pose (camera to world), OpenCV axes


def _camera_cloud(n=2000, seed=0):
    """A table patch 1 m in front of the camera, in the camera frame (z forward)."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(-0.3, 0.3, (n, 2)), rng.uniform(0.9, 1.1, n)]


# ------------------------------------------------------------------------------------------- LZF
def test_lzf_hand_built_streams():
    # a literal run: control byte n-1 (< 32), then n bytes
    assert lzf_decompress(bytes([2]) + b"abc", 3) == b"abc"
    # literal "abc", then a back-reference of length 6 (ctrl (6-2)<<5 | 0, distance-1 = 2): overlapping copy
    assert lzf_decompress(bytes([2]) + b"abc" + bytes([4 << 5, 2]), 9) == b"abcabcabc"
    # a long match: length field 7 plus an extra byte (length = 7 + 10 + 2 = 19), distance 1 (run of 'x')
    assert lzf_decompress(bytes([0]) + b"x" + bytes([7 << 5, 10, 0]), 20) == b"x" * 20
    with pytest.raises(ValueError, match="passes the end"):
        lzf_decompress(bytes([5]) + b"ab", 6)
    with pytest.raises(ValueError, match="before the start"):
        lzf_decompress(bytes([0]) + b"a" + bytes([1 << 5, 9]), 4)
    with pytest.raises(ValueError, match="header says"):
        lzf_decompress(bytes([2]) + b"abc", 4)


@pytest.mark.parametrize("kind", ["random", "repetitive", "floats", "empty", "long"])
def test_lzf_round_trip(kind):
    rng = np.random.default_rng(3)
    data = {
        "random": rng.integers(0, 256, 5000, dtype=np.uint8).tobytes(),
        "repetitive": b"grasp " * 2000,
        "floats": _camera_cloud(3000).astype("<f4").T.copy().tobytes(),
        "empty": b"",
        "long": b"\x00" * 70000 + bytes(range(256)) * 40,
    }[kind]
    comp = lzf_compress(data)
    assert lzf_decompress(comp, len(data)) == data
    if kind in ("repetitive", "long"):
        assert len(comp) < len(data) / 20  # back-references are really used


# ------------------------------------------------------------------------------------------- frames
@pytest.mark.parametrize("fmt", ["ply", "ply_ascii", "pcd_ascii", "pcd_binary", "pcd_binary_compressed"])
def test_camera_frame_file_with_its_pose_lands_in_the_world(tmp_path, fmt):
    pts_cam = _camera_cloud()
    if fmt.startswith("ply"):
        path = write_ply(pts_cam, tmp_path / "c.ply", binary=fmt == "ply")
    else:
        path = write_pcd(pts_cam, tmp_path / "c.pcd", data=fmt[4:])
    obs = Observation.load(path, transform_camera_to_world=CAM)
    expected = pts_cam @ CAM[:3, :3].T + CAM[:3, 3]
    np.testing.assert_allclose(obs.points, expected, atol=1e-5)
    np.testing.assert_allclose(obs.transform_camera_to_world, CAM)
    assert obs.metadata["file_frame"] == "camera"
    # the same file said to be in the world frame keeps its coordinates
    world = Observation.load(path, frame="world")
    np.testing.assert_allclose(world.points, pts_cam, atol=1e-5)


def test_zero_rows_of_a_camera_frame_file_are_holes_and_of_a_world_frame_file_points(tmp_path):
    pts_cam = _camera_cloud()
    pts_cam[::4] = 0.0  # a driver's invalid pixels, written as 0 0 0 instead of NaN
    path = write_ply(pts_cam, tmp_path / "holes.ply")
    obs = Observation.load(path, transform_camera_to_world=CAM)
    assert obs.n_points == 1500 and obs.dropped_invalid == 500
    assert not np.any(np.all(np.isclose(obs.points, CAM[:3, 3]), axis=1))  # none left at the camera's centre
    world = Observation.load(path, frame="world")  # a world point may lie at the origin; its 500 copies are one
    assert world.n_points == 1501 and world.dropped_duplicate == 499 and world.dropped_invalid == 0


def test_a_camera_frame_cloud_behind_the_camera_warns_with_the_opengl_flip(tmp_path):
    from grasp_opt import ImplausibleInputWarning

    opengl = _camera_cloud() * [1.0, -1.0, -1.0]  # y up, looking along -z
    path = write_ply(opengl, tmp_path / "gl.ply")
    with pytest.warns(ImplausibleInputWarning, match=r"2000 of the 2000 points have z <= 0 .*\[1, -1, -1\]"):
        Observation.load(path, transform_camera_to_world=CAM)
    # a body frame (ROS camera_link: x forward, z up) with that frame's own pose is moved exactly, as before
    body = _camera_cloud()[:, [2, 0, 1]] * [1.0, -1.0, -1.0]  # x = z_cv, y = -x_cv, z = -y_cv
    T_body = CAM.copy()
    T_body[:3, :3] = CAM[:3, :3] @ np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ImplausibleInputWarning)  # half its points have z <= 0: a warning, no error
        obs = Observation.from_camera_points(body, T_body)
    np.testing.assert_allclose(obs.points, _camera_cloud() @ CAM[:3, :3].T + CAM[:3, 3], atol=1e-9)
    holes = _camera_cloud()
    holes[:1500] = 0.0  # an organised cloud whose invalid pixels are 0 0 0: holes, not points behind the camera
    obs = Observation.from_camera_points(holes, CAM)
    assert obs.n_points == 500 and obs.dropped_invalid == 1500


def test_a_point_file_without_a_frame_is_refused(tmp_path):
    path = write_pcd(_camera_cloud(), tmp_path / "c.pcd")
    with pytest.raises(ObservationError, match=r"c\.pcd: which frame.*transform_camera_to_world=T.*frame='world'"):
        Observation.load(path)
    with pytest.raises(ObservationError, match="frame='camera' needs transform_camera_to_world"):
        Observation.load(path, frame="camera")
    with pytest.raises(ObservationError, match="frame must be 'camera' or 'world'"):
        Observation.load(path, frame="base")


def test_camera_pose_from_a_file(tmp_path):
    np.savetxt(tmp_path / "pose.txt", CAM)
    path = write_ply(_camera_cloud(), tmp_path / "c.ply")
    obs = Observation.load(path, transform_camera_to_world=tmp_path / "pose.txt")
    np.testing.assert_allclose(obs.points, _camera_cloud() @ CAM[:3, :3].T + CAM[:3, 3], atol=1e-5)


def test_pcd_with_extra_fields_counts_and_nan_holes(tmp_path):
    rng = np.random.default_rng(2)
    n = 300
    xyz = _camera_cloud(n).astype("<f4")
    xyz[7] = np.nan
    rgb = rng.integers(0, 2**24, n).astype("<u4")
    normal = rng.normal(size=(n, 3)).astype("<f4")
    header = (
        "VERSION 0.7\nFIELDS rgb x y z normal\nSIZE 4 4 4 4 4\nTYPE U F F F F\nCOUNT 1 1 1 1 3\n"
        f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\n"
    )
    rec = np.zeros(n, dtype=[("rgb", "<u4"), ("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("normal", "<f4", (3,))])
    rec["rgb"], rec["x"], rec["y"], rec["z"], rec["normal"] = rgb, *xyz.T, normal
    (tmp_path / "b.pcd").write_bytes((header + "DATA binary\n").encode() + rec.tobytes())
    soa = rgb.tobytes() + xyz[:, 0].tobytes() + xyz[:, 1].tobytes() + xyz[:, 2].tobytes() + normal.tobytes()
    comp = lzf_compress(soa)
    (tmp_path / "c.pcd").write_bytes(
        (header + "DATA binary_compressed\n").encode() + struct.pack("<II", len(comp), len(soa)) + comp
    )
    rows = [f"{c} {x} {y} {z} {a} {b} {d}" for c, (x, y, z), (a, b, d) in zip(rgb, xyz, normal, strict=True)]
    (tmp_path / "a.pcd").write_text(header + "DATA ascii\n" + "\n".join(rows) + "\n")
    for name in ("a.pcd", "b.pcd", "c.pcd"):
        got = read_pcd(tmp_path / name)
        np.testing.assert_allclose(got, xyz, atol=1e-6, equal_nan=True)
        obs = Observation.load(tmp_path / name, transform_camera_to_world=CAM)
        assert obs.n_points == n - 1 and obs.dropped_invalid == 1


# ------------------------------------------------------------------------------------------- parse errors
def _pcd_header(n, data, fields="x y z"):
    k = len(fields.split())
    return (
        f"VERSION 0.7\nFIELDS {fields}\nSIZE {' '.join(['4'] * k)}\nTYPE {' '.join(['F'] * k)}\n"
        f"COUNT {' '.join(['1'] * k)}\nWIDTH {n}\nHEIGHT 1\nPOINTS {n}\nDATA {data}\n"
    )


def test_bad_pcd_files_name_the_file(tmp_path):
    pts = _camera_cloud(200).astype("<f4")
    cases = {
        "empty.pcd": (_pcd_header(0, "ascii").encode(), r"empty\.pcd: the PCD file holds no points"),
        "zero_bytes.pcd": (b"", r"zero_bytes\.pcd: PCD header has no DATA line"),
        "short_binary.pcd": (
            _pcd_header(200, "binary").encode() + pts.tobytes()[:1000],
            r"short_binary\.pcd: truncated: the header says 200 points \(2400 bytes\).*1000 bytes",
        ),
        "short_ascii.pcd": (
            (_pcd_header(200, "ascii") + "\n".join("0.1 0.2 0.3" for _ in range(150))).encode(),
            r"short_ascii\.pcd: truncated: the header says 200 points, the file has 150 rows",
        ),
        "text.pcd": (
            (_pcd_header(2, "ascii") + "0.1 0.2 0.3\n0.1 abc 0.3\n").encode(),
            r"text\.pcd: row 1 is not numeric",
        ),
        "bad_points.pcd": (
            _pcd_header(2, "ascii").replace("POINTS 2", "POINTS two").encode(),
            r"bad_points\.pcd: could not parse the PCD file \(ValueError",
        ),
        "no_xyz.pcd": (_pcd_header(1, "ascii", "a b c").encode() + b"1 2 3\n", r"no_xyz\.pcd: PCD lacks x, y, z"),
        "lzw.pcd": (_pcd_header(1, "lzw").encode(), r"lzw\.pcd: PCD DATA 'lzw' is not supported"),
        "short_compressed.pcd": (
            _pcd_header(200, "binary_compressed").encode() + struct.pack("<II", 500, 2400) + b"\x00" * 100,
            r"short_compressed\.pcd: truncated: 500 bytes of compressed data declared, 100 present",
        ),
        "corrupt_compressed.pcd": (
            _pcd_header(2, "binary_compressed").encode() + struct.pack("<II", 3, 24) + bytes([31, 1, 2]),
            r"corrupt_compressed\.pcd: corrupt binary_compressed \(LZF\) data",
        ),
        "wrong_size_compressed.pcd": (
            _pcd_header(2, "binary_compressed").encode() + struct.pack("<II", 3, 20) + bytes([1, 1, 2]),
            r"wrong_size_compressed\.pcd: binary_compressed data decompresses to 20 bytes but 2 points .* need 24",
        ),
    }
    for name, (content, pattern) in cases.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(ObservationError, match=pattern):
            Observation.load(tmp_path / name, frame="world")


def test_bad_ply_files_name_the_file(tmp_path):
    head = (
        "ply\nformat {fmt} 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    )
    pts = _camera_cloud(200).astype("<f4")
    cases = {
        "empty.ply": (head.format(fmt="ascii", n=0).encode(), r"empty\.ply: the PLY file has no vertices"),
        "short.ply": (
            head.format(fmt="binary_little_endian", n=200).encode() + pts.tobytes()[:600],
            r"short\.ply: truncated: the header says 200 vertices",
        ),
        "text.ply": (head.format(fmt="ascii", n=1).encode() + b"1 x 3\n", r"text\.ply: vertex 0 is not numeric"),
        "short_ascii.ply": (
            head.format(fmt="ascii", n=3).encode() + b"1 2 3\n",
            r"short_ascii\.ply: truncated: the header says 3 vertices, the file has 1",
        ),
        "not.ply": (b"solid x\n", r"not\.ply: not a PLY file"),
        "bad_count.ply": (head.format(fmt="ascii", n="many").encode(), r"bad_count\.ply: could not parse"),
    }
    for name, (content, pattern) in cases.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(ObservationError, match=pattern):
            Observation.load(tmp_path / name, frame="world")


def test_a_ply_with_an_element_before_its_vertices_reads_the_vertices(tmp_path):
    # MeshLab writes a camera element first; its items precede the vertices in the body
    from grasp_opt.perception.io import read_ply

    pts = _camera_cloud(200)
    head = (
        "ply\nformat {fmt} 1.0\nelement camera 1\nproperty float view_px\nproperty uchar flag\nelement vertex 200\n"
        "property float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\n"
        "end_header\n"
    )
    binary = head.format(fmt="binary_little_endian").encode() + struct.pack("<fB", 1.0, 7) + pts.astype("<f4").tobytes()
    (tmp_path / "cam_first.ply").write_bytes(binary)
    np.testing.assert_allclose(read_ply(tmp_path / "cam_first.ply"), pts, atol=1e-6)
    text = head.format(fmt="ascii") + "1.0 7\n" + "\n".join(" ".join(f"{v:.7f}" for v in p) for p in pts) + "\n"
    (tmp_path / "cam_first_ascii.ply").write_text(text)
    np.testing.assert_allclose(read_ply(tmp_path / "cam_first_ascii.ply"), pts, atol=1e-6)
    listed = binary.replace(b"property uchar flag\n", b"property list uchar int ids\n")
    (tmp_path / "listed.ply").write_bytes(listed)
    with pytest.raises(
        ObservationError, match=r"listed\.ply: the element 'camera' stored before the vertices has list"
    ):
        read_ply(tmp_path / "listed.ply")


def test_an_all_nan_cloud_and_a_tiny_cloud_are_refused(tmp_path):
    write_pcd(np.full((50, 3), np.nan), tmp_path / "nan.pcd")
    with pytest.raises(ObservationError, match=r"nan\.pcd: every point of the file is NaN"):
        Observation.load(tmp_path / "nan.pcd", frame="world")
    write_pcd(_camera_cloud(3), tmp_path / "three.pcd", data="ascii")
    with pytest.raises(ObservationError, match=r"three\.pcd: the observation holds 3 valid point\(s\); at least 100"):
        Observation.load(tmp_path / "three.pcd", transform_camera_to_world=CAM)


def test_reads_a_binary_compressed_pcd_written_by_open3d():
    """tests/data/open3d_binary_compressed.pcd was written once by Open3D 0.20 (write_point_cloud with
    compressed=True; fields x y z normal_x normal_y normal_z rgb) from these points:"""
    from pathlib import Path

    rng = np.random.default_rng(7)
    pts = np.c_[rng.uniform(-0.3, 0.3, (300, 2)), rng.uniform(0.9, 1.1, 300)]
    path = Path(__file__).parent / "data" / "open3d_binary_compressed.pcd"
    assert b"DATA binary_compressed" in path.read_bytes()[:400]
    np.testing.assert_allclose(read_pcd(path), pts, atol=1e-7)
