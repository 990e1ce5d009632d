"""Each robot-dependent rule has one definition (kinematics.HandMetadata, kinematics.ik), and the code uses it."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from kinematics import PREGRASP_TOLERANCE, RobotModelError, load_robot
from kinematics.metadata import load_metadata
from robots import robot_folder, robot_names

REPO = Path(__file__).resolve().parent.parent
SOURCES = [p for top in ("grasp_opt", "sim", "kinematics", "benchmarks") for p in (REPO / top).rglob("*.py")]

#: (what, a pattern that re-implements it, the one file allowed to hold it)
RULES = [
    ("the pre-grasp pose", r"pregrasp_standoff\s*\*", "kinematics/metadata.py"),
    ("the pre-shape bounds", r"\.preshape\.get\(", "kinematics/metadata.py"),
    ("the arm's structure from its dof count", r"n_arm\s*(==|>=|<=|<|>)\s*\d", None),
    ("the pre-grasp IK tolerances", r"position_tolerance=1e-3,\s*rotation_tolerance=1e-2", None),
]


@pytest.mark.parametrize(("what", "pattern", "home"), RULES, ids=[r[0] for r in RULES])
def test_the_rule_is_written_once(what, pattern, home):
    found = [
        f"{p.relative_to(REPO)}:{text[: m.start()].count(chr(10)) + 1}"
        for p in SOURCES
        for text in [p.read_text()]
        for m in re.finditer(pattern, text)
        if str(p.relative_to(REPO)) != home
    ]
    assert not found, f"{what} is re-implemented at {found}; use its one definition"


@pytest.mark.parametrize("name", robot_names())
def test_the_metadata_gives_the_rules(name):
    robot = load_robot(name)
    meta = robot.metadata
    lo, hi = meta.preshape_bounds()
    assert lo.shape == hi.shape == (len(meta.hand_dofs),) and np.all(lo <= hi)
    T = robot.hand_pose(robot.theta_home)
    T_pre = meta.transform_pregrasp_to_world(T)
    assert np.allclose(T_pre[:3, :3], T[:3, :3])
    assert np.isclose((T[:3, 3] - T_pre[:3, 3]) @ T[:3, 0], meta.pregrasp_standoff)  # backed off along approach
    assert meta.orients_freely == (name == "wam_barrett")  # said by hand.json, not by the dof count
    assert PREGRASP_TOLERANCE.kwargs() == {"position_tolerance": 1e-3, "rotation_tolerance": 1e-2}


def test_an_unknown_arm_orientation_is_refused(tmp_path):
    import json
    import shutil

    folder = tmp_path / "robot"
    shutil.copytree(robot_folder("katana_gripper"), folder)
    meta = json.loads((folder / "hand.json").read_text())
    meta["arm_orientation"] = "planar"
    (folder / "hand.json").write_text(json.dumps(meta))
    with pytest.raises(RobotModelError, match=r"hand.json: field 'arm_orientation' is 'planar'.*vertical_plane"):
        load_metadata(folder / "hand.json")
