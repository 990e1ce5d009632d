"""Property-based tests of the loaders (issue #24 item 5): whatever the input, a loader either loads it or raises
the package's own error class with a message naming the input; never another exception type, never a hang,
never a half-written cache file. Examples are derandomized, so every run (and CI) sees the same inputs."""

from __future__ import annotations

import json
import shutil
import struct
import sys
import types
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from grasp_opt import GraspOptError, Observation
from grasp_opt.perception.io import load_intrinsics, load_transform_camera_to_world, write_pcd, write_ply
from grasp_opt.perception.observation import load_observation
from kinematics import load_robot
from kinematics.errors import KinematicsError
from sim.errors import ObjectError
from sim.mesh_objects import load_mesh_geometry, load_mesh_object

ROOT = Path(__file__).resolve().parents[1]
FUZZ = settings(
    max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
K_GOOD = np.array([[30.0, 0, 7.5], [0, 30.0, 5.5], [0, 0, 1]])  # a 16 x 12 image, 30 degree field of view
T_GOOD = np.array([[1.0, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 1.0], [0, 0, 0, 1]])  # 1 m above, looking down

finite = st.floats(-1e3, 1e3, allow_nan=False)
wild = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -1.0, 1e-300, 1e300, 65.535, np.nan, np.inf, -np.inf]),
)


def _quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # ImplausibleInputWarning and numpy overflow are allowed
        return fn(*args, **kwargs)


def _loads_or_own_error(error, named, fn, *args, **kwargs):
    """``fn(*args)`` returns, or raises ``error`` whose message contains one of ``named`` (the input, or for an
    array argument the quantity derived from it that is at fault: "points" for a depth image's cloud)."""
    try:
        return _quiet(fn, *args, **kwargs)
    except error as exc:
        assert any(str(name) in str(exc) for name in named), f"the error names none of {named}: {exc}"
        return None


# ---------------------------------------------------------------------------------------------- depth, K, pose
depth_arrays = hnp.arrays(
    dtype=st.sampled_from([np.float64, np.float32, np.uint16, np.int32, np.int8, np.bool_]),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=12),
    elements=None,
)


@FUZZ
@given(depth=depth_arrays)
@example(depth=np.full((12, 16), np.nan))
@example(depth=np.full((12, 16), 1e300))
@example(depth=np.zeros((12, 16, 1)))
def test_any_depth_array_loads_or_is_an_observation_error(depth):
    _loads_or_own_error(GraspOptError, ["depth", "points"], Observation.from_depth, depth, K_GOOD, T_GOOD)


@FUZZ
@given(depth=hnp.arrays(np.uint16, hnp.array_shapes(min_dims=2, max_dims=3, min_side=1, max_side=12)))
def test_a_16_bit_png_loads_or_is_an_error_naming_the_file(tmp_path_factory, depth):
    from PIL import Image

    path = tmp_path_factory.mktemp("png") / "depth.png"
    if depth.ndim == 3:
        depth = depth[:, :, :1] if depth.shape[2] < 3 else depth[:, :, :3].astype(np.uint8)
    try:
        Image.fromarray(np.squeeze(depth, axis=2) if depth.ndim == 3 and depth.shape[2] == 1 else depth).save(path)
    except (TypeError, ValueError, OSError):
        return  # PIL cannot write this array; nothing to load
    _loads_or_own_error(GraspOptError, [path], load_observation, path, K=K_GOOD, transform_camera_to_world=T_GOOD)


@FUZZ
@given(data=st.binary(max_size=200), suffix=st.sampled_from([".png", ".npy", ".npz"]))
@example(data=b"\x89PNG\r\n\x1a\n" + b"\0" * 20, suffix=".png")
@example(data=b"\x93NUMPY\x01\x00v\x00{'descr': '<f8', 'fortran_order': False, 'shape': (4, 4), }", suffix=".npy")
def test_random_bytes_as_a_depth_file_are_an_error_naming_it(tmp_path_factory, data, suffix):
    path = tmp_path_factory.mktemp("bytes") / f"depth{suffix}"
    path.write_bytes(data)
    _loads_or_own_error(GraspOptError, [path], load_observation, path, K=K_GOOD, transform_camera_to_world=T_GOOD)


@FUZZ
@given(K=hnp.arrays(np.float64, (3, 3), elements=wild))
@example(K=np.array([[0.0, 0, 7.5], [0, 30, 5.5], [0, 0, 1]]))
@example(K=np.array([[-30.0, 0, 7.5], [0, -30, 5.5], [0, 0, 1]]))
@example(K=np.array([[1e-300, 0, 7.5], [0, 1e-300, 5.5], [0, 0, 1]]))
def test_any_intrinsics_load_or_are_an_error_naming_k(tmp_path_factory, K):
    depth = np.full((12, 16), 1.0)
    _loads_or_own_error(GraspOptError, ["K", "points"], Observation.from_depth, depth, K, T_GOOD)
    path = tmp_path_factory.mktemp("K") / "K.txt"
    path.write_text("\n".join(" ".join(repr(float(v)) for v in row) for row in K))
    _loads_or_own_error(GraspOptError, [path], load_intrinsics, path)


@FUZZ
@given(T=hnp.arrays(np.float64, (4, 4), elements=wild), translation=st.floats(0, 1e12))
@example(T=np.diag([2.0, 2, 2, 1]), translation=0.0)
@example(T=np.eye(4), translation=1e12)
def test_any_camera_pose_loads_or_is_an_error_naming_it(tmp_path_factory, T, translation):
    T = T.copy()
    T[0, 3] += translation
    depth = np.full((12, 16), 1.0)
    _loads_or_own_error(
        GraspOptError, ["transform_camera_to_world", "points"], Observation.from_depth, depth, K_GOOD, T
    )
    pts = np.random.default_rng(0).uniform(-0.3, 0.3, (200, 3))
    _loads_or_own_error(GraspOptError, ["transform_camera_to_world", "points"], Observation.from_points, pts, T)
    path = tmp_path_factory.mktemp("T") / "pose.txt"
    path.write_text("\n".join(" ".join(repr(float(v)) for v in row) for row in T))
    _loads_or_own_error(GraspOptError, [path], load_transform_camera_to_world, path)


@FUZZ
@given(
    text=st.text(alphabet='0123456789.-e ,[]{}:\n"Kabcnaifx', max_size=120),
    suffix=st.sampled_from([".txt", ".json", ".yaml", ".intr", ".tf"]),
)
def test_garbled_calibration_files_are_an_error_naming_them(tmp_path_factory, text, suffix):
    path = tmp_path_factory.mktemp("calib") / f"calib{suffix}"
    path.write_text(text)
    _loads_or_own_error(GraspOptError, [path], load_intrinsics, path)
    _loads_or_own_error(GraspOptError, [path], load_transform_camera_to_world, path)


# ---------------------------------------------------------------------------------------------- point files
def _load_points(path):
    return load_observation(path, frame="world")


@FUZZ
@given(data=st.binary(max_size=300), suffix=st.sampled_from([".ply", ".pcd"]))
def test_random_bytes_as_a_point_file_are_an_error_naming_it(tmp_path_factory, data, suffix):
    path = tmp_path_factory.mktemp("pts") / f"cloud{suffix}"
    path.write_bytes(data)
    _loads_or_own_error(GraspOptError, [path], _load_points, path)


PLY_HEADER = (
    "ply\nformat {fmt} 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
)
PCD_HEADER = (
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT {count}\nWIDTH {n}\nHEIGHT 1\nPOINTS {n}\nDATA {fmt}\n"
)


@FUZZ
@given(
    kind=st.sampled_from(["ply", "pcd"]),
    fmt=st.sampled_from(["ascii", "binary", "binary_little_endian", "binary_big_endian", "binary_compressed", "x"]),
    n=st.sampled_from(["-5", "0", "3", "200", "abc", "10000000000", "99999999999999999999", "1e3", ""]),
    count=st.sampled_from(["1 1 1", "0 1 1", "-1 1 1", "1 1", "9999999999 1 1"]),
    body=st.binary(max_size=120),
    cut=st.integers(0, 200),
)
@example(kind="ply", fmt="ascii", n="-5", count="1 1 1", body=b"", cut=200)
@example(kind="ply", fmt="ascii", n="10000000000", count="1 1 1", body=b"1 2 3\n", cut=200)
@example(kind="ply", fmt="binary_little_endian", n="99999999999999999999", count="1 1 1", body=b"", cut=200)
@example(kind="pcd", fmt="binary", n="-5", count="1 1 1", body=b"\0" * 24, cut=200)
@example(kind="pcd", fmt="binary", n="3", count="9999999999 1 1", body=b"", cut=200)
def test_garbled_and_truncated_headers_are_an_error_naming_the_file(tmp_path_factory, kind, fmt, n, count, body, cut):
    header = (PLY_HEADER if kind == "ply" else PCD_HEADER).format(fmt=fmt, n=n, count=count).encode()
    path = tmp_path_factory.mktemp("hdr") / f"cloud.{kind}"
    path.write_bytes((header + body)[: len(header) * cut // 100 + len(body)])
    _loads_or_own_error(GraspOptError, [path], _load_points, path)


@FUZZ
@given(
    pts=hnp.arrays(np.float64, st.tuples(st.integers(1, 150), st.just(3)), elements=st.floats(-2, 2, width=32)),
    writer=st.sampled_from(["ply", "ply_ascii", "ascii", "binary", "binary_compressed"]),
)
def test_valid_small_clouds_round_trip(tmp_path_factory, pts, writer):
    folder = tmp_path_factory.mktemp("valid")
    if writer.startswith("ply"):
        path = write_ply(pts, folder / "c.ply", binary=writer == "ply")
    else:
        path = write_pcd(pts, folder / "c.pcd", data=writer)
    obs = _loads_or_own_error(GraspOptError, [path], load_observation, path, frame="world", max_range=None)
    if obs is not None:
        np.testing.assert_allclose(np.sort(obs.points, axis=0), np.sort(pts.astype(np.float32), axis=0), atol=1e-5)


# ---------------------------------------------------------------------------------------------- meshes
def _write_mesh(path: Path, V: np.ndarray, F: np.ndarray) -> None:
    if path.suffix == ".obj":  # by hand: out-of-range and negative indices as written
        path.write_text(
            "".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V.tolist())
            + "".join(f"f {a} {b} {c}\n" for a, b, c in (F + 1).tolist())
        )
    elif path.suffix == ".ply":  # by hand, so that bad indices reach the reader
        head = f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty float x\nproperty float y\nproperty float z\n"
        head += f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n"
        path.write_text(
            head
            + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in V.tolist())
            + "".join(f"3 {a} {b} {c}\n" for a, b, c in F.tolist())
        )
    else:  # binary STL: triangles by position, so the indices are always in range
        ok = F[(F >= 0).all(1) & (F < len(V)).all(1)] if len(V) else F[:0]
        with np.errstate(over="ignore"):  # 1e300 becomes inf in float32: a mesh with infinite vertices
            tri = V[ok].astype("<f4") if len(ok) else np.zeros((0, 3, 3), "<f4")
        rec = b"".join(b"\0" * 12 + t.tobytes() + b"\0\0" for t in tri)
        path.write_bytes(b"\0" * 80 + struct.pack("<I", len(tri)) + rec)


meshes = st.integers(0, 8).flatmap(
    lambda nv: st.tuples(
        hnp.arrays(np.float64, (nv, 3), elements=st.one_of(finite, st.sampled_from([0.0, 1e300, np.nan]))),
        hnp.arrays(np.int64, st.tuples(st.integers(0, 10), st.just(3)), elements=st.integers(-2, nv + 1)),
    )
)
TETRA_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


@FUZZ
@given(mesh=meshes, suffix=st.sampled_from([".obj", ".ply", ".stl"]), scale=st.sampled_from([1.0, 1e-3, 1e300]))
@example(mesh=(TETRA_V, TETRA_F), suffix=".obj", scale=1.0)
@example(mesh=(TETRA_V, np.array([[0, 1, 7]])), suffix=".ply", scale=1.0)
@example(mesh=(TETRA_V, np.array([[0, 1, -2]])), suffix=".ply", scale=1.0)
@example(mesh=(TETRA_V, np.array([[0, 0, 1], [1, 1, 1]])), suffix=".obj", scale=1.0)
@example(mesh=(np.full((4, 3), 1e300), TETRA_F), suffix=".stl", scale=1.0)
def test_any_mesh_loads_or_is_an_object_error_naming_it(tmp_path_factory, monkeypatch, mesh, suffix, scale):
    monkeypatch.setenv("GRASP_OPT_CACHE", str(tmp_path_factory.mktemp("cache")))
    V, F = mesh
    path = tmp_path_factory.mktemp("mesh") / f"m{suffix}"
    _write_mesh(path, V, F)
    geo = _loads_or_own_error(ObjectError, [path], load_mesh_geometry, path, scale=scale)
    if geo is not None:
        assert len(geo.faces) and geo.faces.min() >= 0 and geo.faces.max() < len(geo.vertices)


@FUZZ
@given(data=st.binary(max_size=200), suffix=st.sampled_from([".obj", ".ply", ".stl"]))
@example(data=b"ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n", suffix=".ply")
def test_random_bytes_as_a_mesh_are_an_object_error_naming_it(tmp_path_factory, data, suffix):
    path = tmp_path_factory.mktemp("mbytes") / f"m{suffix}"
    path.write_bytes(data)
    _loads_or_own_error(ObjectError, [path], load_mesh_geometry, path)


@pytest.fixture
def fake_coacd(monkeypatch):
    """CoACD replaced by "the mesh's vertices are one piece", failing for a mesh of more than 6 vertices:
    the cache must hold only complete files whether or not the decomposition succeeds."""

    def run_coacd(mesh, **_kw):
        if len(mesh.vertices) > 6:
            raise RuntimeError("fake CoACD failure")
        return [(mesh.vertices, mesh.indices)]

    def mesh(vertices, faces):
        return types.SimpleNamespace(vertices=vertices, indices=faces)

    fake = types.SimpleNamespace(Mesh=mesh, run_coacd=run_coacd, set_log_level=lambda _level: None)
    monkeypatch.setitem(sys.modules, "coacd", fake)


@FUZZ
@given(mesh=meshes, mass=st.sampled_from([None, 0.1]))
@example(mesh=(TETRA_V, TETRA_F), mass=None)
def test_no_half_written_cache_file_is_left(tmp_path_factory, monkeypatch, fake_coacd, mesh, mass):
    cache = tmp_path_factory.mktemp("cache")
    monkeypatch.setenv("GRASP_OPT_CACHE", str(cache))
    path = tmp_path_factory.mktemp("mesh") / "m.obj"
    _write_mesh(path, *mesh)
    try:
        _loads_or_own_error(ObjectError, [path], load_mesh_object, path, mass=mass, allow_open=True, progress=None)
    except RuntimeError as exc:
        assert "fake CoACD" in str(exc)
    for f in cache.rglob("*"):
        if f.is_file():
            assert not f.name.endswith(".tmp.npz"), f"half-written cache file {f}"
            with np.load(f) as z:
                assert z.files


# ---------------------------------------------------------------------------------------------- hand.json
HAND = json.loads((ROOT / "robots" / "wam_barrett" / "hand.json").read_text())
junk = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 5),
    st.floats(allow_nan=True),
    st.text(max_size=4),
    st.lists(st.one_of(st.integers(-2, 2), st.text(max_size=2), st.lists(st.integers(), max_size=2)), max_size=4),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


def _paths(value, prefix=()):
    """Every (key path) in a JSON value, dicts and lists included."""
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _paths(v, (*prefix, i))


HAND_PATHS = [p for p in _paths(HAND) if p]


@pytest.fixture(scope="module")
def robot_template(tmp_path_factory):
    folder = tmp_path_factory.mktemp("robot") / "wam_barrett"
    shutil.copytree(ROOT / "robots" / "wam_barrett", folder)
    return folder


def _mutated(hand, where, value, delete):
    hand = json.loads(json.dumps(hand))
    node = hand
    for k in where[:-1]:
        node = node[k]
    if delete:
        del node[where[-1]]
    else:
        node[where[-1]] = value
    return hand


@FUZZ
@given(where=st.sampled_from(HAND_PATHS), value=junk, delete=st.booleans())
@example(where=("closing_directions", 0, "axis"), value=["a", "b", "c"], delete=False)
@example(where=("arm_joints",), value=[[1], [2]], delete=False)
@example(where=("hand_radius",), value=-0.1, delete=False)
@example(where=("enclosed_volume",), value=None, delete=True)
def test_a_mutated_hand_json_loads_or_is_a_kinematics_error_naming_it(
    tmp_path_factory, robot_template, where, value, delete
):
    folder = tmp_path_factory.mktemp("r") / "robot"
    shutil.copytree(robot_template, folder)
    (folder / "hand.json").write_text(json.dumps(_mutated(HAND, where, value, delete)))
    _loads_or_own_error(KinematicsError, ["hand.json"], load_robot, folder)


@FUZZ
@given(data=st.binary(max_size=100))
@example(data=b"\xff\xfe{")
@example(data=b"[1, 2]")
def test_a_hand_json_of_random_bytes_is_a_kinematics_error_naming_it(tmp_path_factory, robot_template, data):
    folder = tmp_path_factory.mktemp("r") / "robot"
    shutil.copytree(robot_template, folder)
    (folder / "hand.json").write_bytes(data)
    _loads_or_own_error(KinematicsError, ["hand.json"], load_robot, folder)
