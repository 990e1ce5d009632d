"""Pictures of the grasp (grasp_opt.pictures.visualize): the robot's geometry as meshes, titles, the uncropped strip."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from PIL import Image

from grasp_opt import GraspResult
from grasp_opt.pictures.visualize import draw_image_and_candidates, primitive_mesh, robot_meshes, save_grasp_figure


def _closed(faces: np.ndarray) -> bool:
    """Every edge is shared by exactly two triangles (a closed surface)."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def test_primitive_meshes_are_closed_and_of_the_right_size():
    import coal

    for shape, extent in [
        (coal.Box(0.02, 0.04, 0.06), (0.01, 0.02, 0.03)),
        (coal.Capsule(0.01, 0.08), (0.01, 0.01, 0.05)),
        (coal.Cylinder(0.02, 0.1), (0.02, 0.02, 0.05)),
        (coal.Sphere(0.03), (0.03, 0.03, 0.03)),
    ]:
        V, F = primitive_mesh(shape, n=16)
        assert _closed(F), type(shape).__name__
        np.testing.assert_allclose(np.abs(V).max(axis=0), extent, atol=1e-9)
    assert primitive_mesh(coal.Cone(0.1, 0.2)) is None  # not a shape the robots use


def test_robot_meshes_follow_the_geometry_poses(robot):
    rng = np.random.default_rng(0)
    theta = robot.random_theta(rng)
    meshes = robot_meshes(robot, theta)
    assert len(meshes) == len(robot.geom_model.geometryObjects)
    poses = robot.geometry_poses(theta)
    for m, T, g in zip(meshes, poses, robot.geom_model.geometryObjects, strict=True):
        assert m.name == g.name
        local = (m.vertices - T[:3, 3]) @ T[:3, :3]  # back in the geometry's frame: centred on it
        np.testing.assert_allclose((local.max(0) + local.min(0)) / 2, 0, atol=1e-9)
    parts = [m.part for m in meshes]
    assert parts.count("finger") == int(robot.finger_geometry.sum()) and "hand" in parts and "arm" in parts


@pytest.fixture
def planned(recorded_plan):
    """The Katana's plan on a recorded block (tests/data/recorded)."""
    robot, obs, _, res = recorded_plan("katana_single_block_2", "paper", 5)
    return obs, res, robot


def test_the_figure_holds_the_strip_uncropped_at_its_pixel_size(planned, tmp_path):
    obs, res, robot = planned
    assert res.ok
    rng = np.random.default_rng(0)
    strip = np.zeros((240, 1600, 3), np.uint8)
    strip[:] = (0, 255, 0)
    strip[:, :4] = strip[:, -4:] = strip[:4] = strip[-4:] = (255, 0, 255)  # a magenta border to find
    strip[100:140, 700:900] = rng.integers(0, 255, (40, 200, 3))
    out = save_grasp_figure(obs, res, robot, tmp_path / "g.png", strip, "title")
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    magenta = np.abs(img - [255, 0, 255]).sum(axis=2) < 30
    rows, cols = np.nonzero(magenta)
    assert rows.max() - rows.min() + 1 == 240 and cols.max() - cols.min() + 1 == 1600  # every pixel row/column
    assert img.shape[1] >= 1600
    top = img[: rows.min()]  # above the strip: little blank space
    blank_rows = np.all(top > 250, axis=(1, 2)).mean()
    assert blank_rows < 0.2, blank_rows


def test_titles_say_what_is_shown(planned, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    obs, res, robot = planned
    fig, ax = plt.subplots()
    assert draw_image_and_candidates(ax, obs, res) == "rgb"
    depth_only = dataclasses.replace(obs, rgb=None)
    assert draw_image_and_candidates(ax, depth_only, res) == "depth"
    plt.close(fig)
    none = GraspResult(
        "no_grasp", method="paper", reason="none of 3 sampled configurations is feasible", candidates=res.candidates
    )
    captured = {}
    real_savefig = plt.Figure.savefig

    def grab(fig, *a, **k):
        captured["titles"] = [ax.get_title() for ax in fig.axes]
        captured["texts"] = [t.get_text() for t in fig.texts]
        return real_savefig(fig, *a, **k)

    plt.Figure.savefig = grab
    try:
        save_grasp_figure(depth_only, none, robot, tmp_path / "n.png")
        no_grasp = dict(captured)
        save_grasp_figure(obs, res, robot, tmp_path / "y.png")
    finally:
        plt.Figure.savefig = real_savefig
    titles = " | ".join(no_grasp["titles"])
    assert "chosen grasp" not in titles and "no grasp chosen" in titles
    assert titles.startswith("depth image [m]") and "RGB" not in titles
    assert any("none of 3 sampled configurations" in t for t in no_grasp["texts"])  # the reason, in full
    assert len(captured["titles"]) >= 3 and any("close-up" in t for t in captured["titles"])
