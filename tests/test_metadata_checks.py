"""hand.json values checked against the dof ranges (which the model's joint limits bound), and the right field
named when the arm lists disagree."""

from __future__ import annotations

import json
import shutil

import pytest

import robots
from kinematics import RobotModelError, load_robot
from kinematics.metadata import load_metadata


@pytest.fixture
def folder(tmp_path):
    dst = tmp_path / "wam_copy"
    shutil.copytree(robots.robot_folder("wam_barrett"), dst)
    return dst


def _edit(folder, change):
    path = folder / "hand.json"
    raw = json.loads(path.read_text())
    change(raw)
    path.write_text(json.dumps(raw))
    return path


def test_the_shipped_files_pass():
    for name in robots.robot_names():
        load_metadata(robots.robot_folder(name) / "hand.json")


@pytest.mark.parametrize(("key", "value"), [("open", 99.0), ("closed", 3.0), ("open", -0.1), ("closed", -1.0)], ids=str)
def test_open_and_closed_outside_the_dof_range_are_refused(folder, key, value):
    path = _edit(folder, lambda raw: raw["hand_dofs"][1].update({key: value}))
    pattern = rf"hand\.json: field 'hand_dofs\[1\]\.{key}' is {value}, outside the dof's range .*\[0\.0, 2\.44\]"
    with pytest.raises(RobotModelError, match=pattern):
        load_metadata(path)
    with pytest.raises(RobotModelError, match=pattern):
        load_robot(folder)


def test_a_preshape_outside_the_dof_range_is_refused(folder):
    path = _edit(folder, lambda raw: raw["preshape"].update({"f1_flex": [0.0, 3.0]}))
    with pytest.raises(RobotModelError, match=r"field 'preshape\.f1_flex' is \[0\.0, 3\.0\], outside the dof's range"):
        load_metadata(path)


def test_a_short_arm_joints_list_names_arm_joints(folder):
    path = _edit(folder, lambda raw: raw["arm_joints"].pop())
    with pytest.raises(
        RobotModelError,
        match=r"field 'arm_joints' is shorter than 'arm_actuators' \('arm_joints' lists 6 joints, 'arm_actuators' "
        r"7 actuators.*'arm_joints' lacks \['wam_j7'\]",
    ):
        load_metadata(path)


def test_a_short_arm_actuators_list_names_arm_actuators(folder):
    path = _edit(folder, lambda raw: raw["arm_actuators"].pop(2))
    with pytest.raises(
        RobotModelError, match=r"field 'arm_actuators' is shorter than 'arm_joints'.*lacks \['wam_j3'\]"
    ):
        load_metadata(path)


def _edit_model(folder, old: str, new: str) -> None:
    path = folder / "wam_barrett.xml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_a_missing_mesh_file_is_named_with_where_it_was_looked_for(folder):
    _edit_model(
        folder,
        "<worldbody>",
        '<asset><mesh name="palm" file="palm.stl"/><mesh name="f" file="f.obj"/></asset>\n  <worldbody>',
    )
    with pytest.raises(
        RobotModelError,
        match=r"2 asset file\(s\) missing: palm\.stl \(<mesh name='palm'>, looked "
        rf"for at {folder}/palm\.stl\); f\.obj",
    ):
        load_robot(folder)


def test_an_inverted_joint_range_is_named(folder):
    import re

    text = (folder / "wam_barrett.xml").read_text()
    lo, hi = re.search(r'name="wam_j2"[^>]*range="(\S+) (\S+)"', text).groups()
    _edit_model(folder, f'range="{lo} {hi}"', f'range="{hi} {lo}"')
    with pytest.raises(
        RobotModelError,
        match=rf"<joint name='wam_j2'> has range=\"{hi} {lo}\": the lower bound "
        "exceeds the upper one; swap them",
    ):
        load_robot(folder)


def test_a_misspelt_element_is_named_not_a_keyframe_size(folder):
    _edit_model(folder, '<joint name="wam_j3"', '<jiont name="wam_j3"')  # was "Keyframe size does not match"
    with pytest.raises(
        RobotModelError,
        match=r"<jiont name='wam_j3'> in <body name='\w+'> is not an MJCF body "
        r"element \(misspelt\?",
    ):
        load_robot(folder)
    from kinematics._checks import mujoco_complaint

    assert "unrecognized element" in mujoco_complaint(folder / "wam_barrett.xml")  # what it adds when Pinocchio fails


def test_a_drive_hold_mode_is_read_and_an_unknown_one_is_named(folder):
    assert load_metadata(folder / "hand.json").drive.hold == "position"  # the default, where the file says none
    path = _edit(folder, lambda raw: raw["drive"].update({"hold": "torque"}))
    assert load_metadata(path).drive.hold == "torque"
    path = _edit(folder, lambda raw: raw["drive"].update({"hold": "stiff"}))
    with pytest.raises(RobotModelError, match=r"hand\.json: field 'drive\.hold' must be one of position, torque"):
        load_metadata(path)
