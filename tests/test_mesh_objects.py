"""User meshes: loaded, decomposed into convex pieces (cached), simulated; bad meshes get clear errors."""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest
import trimesh

from sim.errors import ObjectError
from sim.mesh_objects import load_mesh_object
from sim.scene import make_scene


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASP_OPT_CACHE", str(tmp_path / "cache"))


def test_a_concave_mesh_becomes_several_pieces_and_is_cached(tmp_path, wam):
    path = tmp_path / "ring.stl"
    trimesh.creation.torus(0.06, 0.018, major_sections=20, minor_sections=10).export(path)
    t0 = time.perf_counter()
    obj = load_mesh_object(path, mass=0.2)
    first = time.perf_counter() - t0
    assert len(obj.parts) > 1 and obj.mass == 0.2
    assert max(obj.extents) == pytest.approx(0.156, abs=0.005)
    t0 = time.perf_counter()
    again = load_mesh_object(path, mass=0.2)
    assert time.perf_counter() - t0 < first and len(again.parts) == len(obj.parts)
    scene = make_scene("single", wam, seed=0, mesh_object=obj)
    model, data = scene.model("arm"), scene.initial_data("arm")
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert data.xpos[model.body("object_0").id][2] > 0


@pytest.mark.parametrize("fmt", ["obj", "ply"])
def test_formats_and_default_mass(tmp_path, fmt):
    path = tmp_path / f"box.{fmt}"
    trimesh.creation.box((0.05, 0.06, 0.07)).export(path)
    obj = load_mesh_object(path)
    assert obj.mass == pytest.approx(0.05 * 0.06 * 0.07 * 500, rel=1e-6)
    np.testing.assert_allclose(sorted(obj.extents), [0.05, 0.06, 0.07], atol=1e-6)


def test_bad_meshes(tmp_path):
    mm = tmp_path / "mm.stl"
    trimesh.creation.box((50.0, 60.0, 70.0)).export(mm)
    with pytest.raises(ObjectError, match="millimetres"):
        load_mesh_object(mm)
    assert load_mesh_object(mm, scale=0.001).extents[2] == pytest.approx(0.07)
    open_mesh = trimesh.creation.box((0.05, 0.05, 0.05))
    open_mesh.faces = open_mesh.faces[:-2]
    op = tmp_path / "open.obj"
    open_mesh.export(op)
    with pytest.raises(ObjectError, match="not closed"):
        load_mesh_object(op)
    empty = tmp_path / "empty.obj"
    empty.write_text("# nothing\n")
    with pytest.raises(ObjectError, match="empty|could not read"):
        load_mesh_object(empty)
    with pytest.raises(ObjectError, match="no such"):
        load_mesh_object(tmp_path / "missing.stl")
    with pytest.raises(ObjectError, match=r"\.obj, \.stl or \.ply"):
        load_mesh_object(tmp_path / "x.dae")
