"""User meshes: read by position (textured OBJ as distributed, STL, PLY), repaired, decomposed into convex pieces
(cached, with progress), simulated; really open and bad meshes get clear errors."""

from __future__ import annotations

import time
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh
from PIL import Image

from sim.errors import ObjectError
from sim.mesh_objects import cache_dir, load_mesh_geometry, load_mesh_object
from sim.scene import make_scene


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASP_OPT_CACHE", str(tmp_path / "cache"))


def _can(r=0.035, h=0.12, n=24):
    """A closed n-gon prism (a can), outward faces, and its exact volume."""
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.c_[r * np.cos(ang), r * np.sin(ang)]
    V = np.vstack([np.c_[ring, np.zeros(n)], np.c_[ring, np.full(n, h)], [[0, 0, 0], [0, 0, h]]])
    F = []
    for i in range(n):
        j = (i + 1) % n
        F += [(i, j, n + j), (i, n + j, n + i), (2 * n, j, i), (2 * n + 1, n + i, n + j)]
    return V, np.array(F), 0.5 * n * r * r * np.sin(2 * np.pi / n) * h


def _write_textured_obj(folder: Path, V, F, duplicate_positions: bool) -> Path:
    """A textured OBJ as scanned household meshes come: an .mtl with a PNG texture, every face corner its own
    texture coordinate (an atlas: each position appears under several vt), per-face normals. With
    ``duplicate_positions`` the v list repeats each position per corner too, as some exporters write it."""
    rng = np.random.default_rng(0)
    lines = ["# scanned object", "mtllib scan.mtl", "o scan"]
    if duplicate_positions:
        lines += [f"v {x:.7f} {y:.7f} {z:.7f}" for x, y, z in V[F.reshape(-1)]]
    else:
        lines += [f"v {x:.7f} {y:.7f} {z:.7f}" for x, y, z in V]
    lines += [f"vt {u:.6f} {v:.6f}" for u, v in rng.uniform(0, 1, (3 * len(F), 2))]
    lines += ["vn {:.4f} {:.4f} {:.4f}".format(*n) for n in trimesh.Trimesh(V, F, process=False).face_normals]
    lines += ["usemtl skin", "s 1"]
    for k, f in enumerate(F):
        vi = [3 * k + c + 1 for c in range(3)] if duplicate_positions else [f[c] + 1 for c in range(3)]
        lines.append("f " + " ".join(f"{vi[c]}/{3 * k + c + 1}/{k + 1}" for c in range(3)))
    path = folder / "scan.obj"
    path.write_text("\n".join(lines) + "\n")
    (folder / "scan.mtl").write_text("newmtl skin\nKa 1 1 1\nKd 1 1 1\nmap_Kd scan.png\n")
    Image.fromarray(rng.integers(0, 255, (32, 32, 3), dtype=np.uint8)).save(folder / "scan.png")
    return path


@pytest.mark.parametrize("duplicate_positions", [False, True])
def test_a_textured_obj_as_distributed_loads(tmp_path, duplicate_positions):
    V, F, volume = _can()
    path = _write_textured_obj(tmp_path, V, F, duplicate_positions)
    # the issue: read per corner, the texture seams split the vertices and the mesh is not watertight
    assert not trimesh.load(path, force="mesh", process=True).is_watertight
    geo = load_mesh_geometry(path)
    assert geo.closed and len(geo.vertices) == len(V) and len(geo.faces) == len(F)
    assert geo.repairs["merged_vertices"] == (3 * len(F) - len(V) if duplicate_positions else 0)
    messages: list[str] = []
    obj = load_mesh_object(path, progress=messages.append)
    assert obj.mass == pytest.approx(volume * 500, rel=1e-6)
    np.testing.assert_allclose(sorted(obj.extents), [0.07, 0.07, 0.12], atol=2e-3)
    assert any("convex decomposition of 96 faces" in m and "expect about" in m for m in messages)
    assert any(f"cached as {cache_dir()}" in m for m in messages)


def test_a_concave_mesh_becomes_several_pieces_and_is_cached(tmp_path, wam):
    path = tmp_path / "ring.stl"
    trimesh.creation.torus(0.06, 0.018, major_sections=20, minor_sections=10).export(path)
    t0 = time.perf_counter()
    messages: list[str] = []
    obj = load_mesh_object(path, mass=0.2, progress=messages.append)
    first = time.perf_counter() - t0
    assert len(obj.parts) > 1 and obj.mass == 0.2
    assert max(obj.extents) == pytest.approx(0.156, abs=0.005)
    # STL stores every triangle's corners separately: merged by position into one closed surface
    assert any("merged vertices: " in m for m in messages)
    assert any("convex decomposition of 400 faces" in m for m in messages)
    assert any(m.startswith("ring.stl: ") and " s; cached as " in m for m in messages)
    t0 = time.perf_counter()
    again_messages: list[str] = []
    again = load_mesh_object(path, mass=0.2, progress=again_messages.append)
    assert time.perf_counter() - t0 < first and len(again.parts) == len(obj.parts)
    assert any("from the cache" in m and str(cache_dir()) in m for m in again_messages)
    assert len(list(cache_dir().glob("*.npz"))) == 1
    scene = make_scene("single", wam, seed=0, mesh_object=obj)
    model, data = scene.model("arm"), scene.initial_data("arm")
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert data.xpos[model.body("object_0").id][2] > 0


@pytest.mark.parametrize("fmt", ["obj", "ply", "stl"])
def test_formats_default_mass_and_the_mass_option(tmp_path, fmt):
    path = tmp_path / f"box.{fmt}"
    trimesh.creation.box((0.05, 0.06, 0.07)).export(path)
    obj = load_mesh_object(path, progress=None)
    assert obj.mass == pytest.approx(0.05 * 0.06 * 0.07 * 500, rel=1e-6)
    np.testing.assert_allclose(sorted(obj.extents), [0.05, 0.06, 0.07], atol=1e-6)
    assert load_mesh_object(path, mass=0.35, progress=None).mass == 0.35
    with pytest.raises(ObjectError, match=r"mass must be in \(0, 20\] kg"):
        load_mesh_object(path, mass=-1.0)


def test_safe_repairs(tmp_path):
    # inside out, with a duplicated face, a degenerate face and a small hole (the faces around one vertex)
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    V, F = sphere.vertices, sphere.faces[:, ::-1]  # every face wound inward
    around = np.flatnonzero((F == 0).any(axis=1))
    F = np.delete(F, around, axis=0)
    F = np.vstack([F, F[:1][:, ::-1], [[1, 1, 2]]])
    path = tmp_path / "scan.ply"
    trimesh.Trimesh(V, F, process=False).export(path)
    geo = load_mesh_geometry(path)
    assert geo.closed and geo.orientable and geo.non_manifold_edges == 0
    assert geo.repairs["duplicate_faces"] == 1 and geo.repairs["degenerate_faces"] == 1
    assert geo.repairs["filled_holes"] == 1 and geo.repairs["inverted_components"] == 1
    assert geo.volume() == pytest.approx(sphere.volume, rel=0.01)
    assert trimesh.Trimesh(geo.vertices, geo.faces, process=False).is_watertight
    obj = load_mesh_object(path, progress=None)
    assert obj.mass == pytest.approx(sphere.volume * 500, rel=0.01)


def test_a_hollow_part_keeps_its_cavity_inside(tmp_path):
    # a box with a closed inner shell (both wound outward, as a modeller exports a hollow part) and a die loose in
    # the cavity: the shell's volume is taken off, the die's counted (the cavity was turned outward, as solid)
    outer, inner = trimesh.creation.box((0.1, 0.1, 0.1)), trimesh.creation.box((0.08, 0.08, 0.08))
    die = trimesh.creation.box((0.02, 0.02, 0.02))
    trimesh.util.concatenate([outer, inner, die]).export(tmp_path / "hollow.obj")
    geo = load_mesh_geometry(tmp_path / "hollow.obj")
    assert geo.repairs["cavities"] == 1 and geo.repairs["inverted_components"] == 1
    assert geo.volume() == pytest.approx(0.1**3 - 0.08**3 + 0.02**3, rel=1e-9)
    trimesh.util.concatenate([outer, die.apply_translation([0.2, 0.0, 0.0])]).export(tmp_path / "two.obj")
    apart = load_mesh_geometry(tmp_path / "two.obj")  # two solids side by side: no cavity
    assert apart.repairs["cavities"] == 0 and apart.volume() == pytest.approx(0.1**3 + 0.02**3, rel=1e-9)


def _punch(F: np.ndarray, centres) -> np.ndarray:
    """``F`` without the faces around each vertex in ``centres`` (one small hole per vertex)."""
    return F[~np.isin(F, centres).any(axis=1)]


def test_several_small_holes_are_closed(tmp_path):
    # scans have several small holes; each gets its own centroid vertex
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    far = int(np.argmin(sphere.vertices @ sphere.vertices[0]))  # the vertex opposite vertex 0
    path = tmp_path / "holes.obj"
    trimesh.Trimesh(sphere.vertices, _punch(sphere.faces, [0, 7, far]), process=False).export(path)
    geo = load_mesh_geometry(path)
    assert geo.closed and geo.orientable and geo.non_manifold_edges == 0 and geo.repairs["filled_holes"] == 3
    assert len(geo.vertices) == len(sphere.vertices) and geo.faces.max() == len(geo.vertices) - 1
    assert trimesh.Trimesh(geo.vertices, geo.faces, process=False).is_watertight
    assert geo.volume() == pytest.approx(sphere.volume, rel=0.01)
    obj = load_mesh_object(path, progress=None)
    assert obj.mass == pytest.approx(sphere.volume * 500, rel=0.01)


def test_a_collapsed_pocket_is_dropped_not_left_as_a_sliver(tmp_path):
    # as in a scan: a vertex written twice (a, a2) and a tiny pocket on the surface edge (a, b) whose two
    # faces become one triangle wound both ways once a and a2 are merged; kept once, it was a flap with two
    # boundary edges ("open: 2 boundary edges in 1 hole")
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    V, F = sphere.vertices, sphere.faces
    a, b = F[0, :2]
    n = len(V)
    tip = (V[a] + V[b]) / 2 * 1.002  # 0.1 mm off the surface
    V = np.vstack([V, V[a], tip])
    F = np.vstack([F, [(n, b, n + 1), (b, a, n + 1)]])
    path = tmp_path / "pocket.obj"
    trimesh.Trimesh(V, F, process=False).export(path)
    geo = load_mesh_geometry(path)
    assert geo.repairs["merged_vertices"] == 1 and geo.repairs["two_sided_faces"] == 2
    assert geo.repairs["duplicate_faces"] == 0 and geo.repairs["filled_holes"] == 0
    assert geo.closed and geo.orientable and geo.non_manifold_edges == 0
    assert len(geo.vertices) == len(sphere.vertices) and len(geo.faces) == len(sphere.faces)
    assert trimesh.Trimesh(geo.vertices, geo.faces, process=False).is_watertight
    assert geo.volume() == pytest.approx(sphere.volume, rel=1e-6)  # the OBJ stores 8 digits


def test_open_meshes_are_refused_with_the_count_and_the_fix(tmp_path):
    open_box = trimesh.creation.box((0.05, 0.05, 0.05))
    open_box.faces = open_box.faces[:-2]  # one side missing: not a small hole
    op = tmp_path / "open.obj"
    open_box.export(op)
    with pytest.raises(ObjectError, match=r"open\.obj: the mesh is open: 4 boundary edges in 1 hole\(s\).*allow_open"):
        load_mesh_object(op)
    with pytest.raises(ObjectError, match="pass mass"):
        load_mesh_object(op, allow_open=True)
    geo = load_mesh_geometry(op)  # allow_open=True with mass decomposes it anyway (CoACD takes 15-35 s here)
    assert not geo.closed and geo.boundary_edges == 4 and geo.holes == 1 and geo.repairs["filled_holes"] == 0
    V, F, _ = _can()
    cup = F[~((F == len(V) - 1).any(axis=1))]  # no lid: a cup is really open
    path = tmp_path / "cup.stl"
    trimesh.Trimesh(V, cup, process=False).export(path)
    with pytest.raises(ObjectError, match=r"cup\.stl: the mesh is open: 24 boundary edges in 1 hole"):
        load_mesh_object(path)


def test_a_non_manifold_mesh_is_decomposed_after_remeshing(tmp_path):
    a = trimesh.creation.box((0.04, 0.04, 0.04))
    b = trimesh.creation.box((0.04, 0.04, 0.04))
    b.apply_translation([0.04, 0.04, 0.0])  # touches the first along one edge
    path = tmp_path / "pair.stl"
    trimesh.util.concatenate([a, b]).export(path)
    geo = load_mesh_geometry(path)
    assert geo.closed and geo.non_manifold_edges >= 1
    messages: list[str] = []
    obj = load_mesh_object(path, progress=messages.append)
    assert any("shared by more than two faces" in m for m in messages)
    assert obj.mass == pytest.approx(2 * 0.04**3 * 500, rel=0.25)


def test_bad_meshes(tmp_path):
    mm = tmp_path / "mm.stl"
    trimesh.creation.box((50.0, 60.0, 70.0)).export(mm)
    with pytest.raises(ObjectError, match="millimetres"):
        load_mesh_object(mm)
    assert load_mesh_object(mm, scale=0.001, progress=None).extents[2] == pytest.approx(0.07)
    cm = tmp_path / "cm.stl"
    trimesh.creation.cylinder(radius=4.0, height=20.0).export(cm)  # a 20 cm mug modelled in centimetres
    with pytest.raises(ObjectError, match=r"looks like centimetres \(scale=0\.01: 0\.2 m across\) or millimetres"):
        load_mesh_object(cm)
    for bad in ("0.01", None, True):
        with pytest.raises(ObjectError, match="scale must be a positive number"):
            load_mesh_object(cm, scale=bad)
    with pytest.raises(ObjectError, match=r"mass must be in \(0, 20\] kg \(a number\)"):
        load_mesh_object(cm, scale=0.01, mass="1")
    tabs = tmp_path / "tabs.obj"  # OBJ separates its fields by any whitespace
    tabs.write_text("v\t0 0 0\nv\t0.1 0 0\nv\t0 0.1 0\nv\t0 0 0.1\nf\t1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    assert load_mesh_geometry(tabs).closed
    empty = tmp_path / "empty.obj"
    empty.write_text("# nothing\n")
    with pytest.raises(ObjectError, match=r"empty\.obj: the mesh is empty"):
        load_mesh_object(empty)
    bad_index = tmp_path / "bad.obj"
    bad_index.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(ObjectError, match=r"bad\.obj: a face refers to vertex 9, but the file has 3"):
        load_mesh_object(bad_index)
    text = tmp_path / "text.obj"
    text.write_text("v 0 zero 0\n")
    with pytest.raises(ObjectError, match=r"text\.obj: line 1: a vertex is not numeric"):
        load_mesh_object(text)
    points_only = tmp_path / "points.ply"
    trimesh.PointCloud(np.random.default_rng(0).uniform(0, 0.1, (50, 3))).export(points_only)
    with pytest.raises(ObjectError, match=r"points\.ply: the mesh is empty|could not read"):
        load_mesh_object(points_only)
    with pytest.raises(ObjectError, match="no such"):
        load_mesh_object(tmp_path / "missing.stl")
    with pytest.raises(ObjectError, match=r"\.obj, \.stl or \.ply"):
        load_mesh_object(tmp_path / "x.dae")
