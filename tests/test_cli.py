"""The ``grasp-opt`` command: robots, render-robot, objects, demo (the README's main job), error exits."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from grasp_opt_cli.main import main


def test_robots_lists_names_dimensions_and_joints(capsys):
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    assert "katana_gripper" in out and "theta dimension: 6" in out
    assert "wam_barrett" in out and "theta dimension: 11" in out and "bh_f1_dist x0.344" in out


def test_render_robot_and_objects_write_pngs(tmp_path):
    assert main(["render-robot", "katana_gripper", "--out", str(tmp_path / "k.png"), "--width", "160", "--height",
                 "120"]) == 0  # fmt: skip
    img = Image.open(tmp_path / "k.png")
    colours = np.unique(np.asarray(img).reshape(-1, 3), axis=0)
    assert img.size == (160, 120) and len(colours) > 20  # a picture, not a blank
    assert main(["objects", "--out", str(tmp_path / "o.png")]) == 0
    assert Image.open(tmp_path / "o.png").size[0] > 800


def test_unknown_robot_exits_with_a_clear_message(capsys, tmp_path):
    assert main(["render-robot", "no_such_robot", "--out", str(tmp_path / "x.png")]) == 2
    assert "katana_gripper" in capsys.readouterr().err


@pytest.mark.parametrize("robot,scene", [("wam_barrett", "clutter_kitchen"), ("katana_gripper", "single")])
def test_demo_runs_end_to_end(robot, scene, tmp_path, capsys):
    out = tmp_path / "demo.png"
    assert main(["demo", "--robot", robot, "--scene", scene, "--seed", "1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "timings [s]" in text and ("execution (arm mode)" in text or "no grasp" in text)
    assert Image.open(out).size[0] > 600
