"""The judge's calibration in small: the ideal grasps of sim.ideal_grasps lift (floating hand), the measured
hand capacity is the hand's, and the benchmark aggregates, excludes and resumes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from grasp_opt.methods.section_grasps import TRIPOD_WIDTH
from sim.harness import run_trial
from sim.ideal_grasps import hand_capacity, ideal_grasp, object_limits, primitive_points
from sim.objects import Primitive
from sim.scene import make_scene


@pytest.mark.parametrize(
    ("robot_name", "cls", "seed"),
    [("katana_gripper", "foam", 14000), ("wam_barrett", "block", 3000)],
)
def test_ideal_grasps_lift_in_floating_mode(robot_name, cls, seed, request):
    robot = request.getfixturevalue("wam" if robot_name == "wam_barrett" else "katana")
    scene = make_scene("single", robot, seed=seed, object_class=cls)
    grasp = ideal_grasp(scene)
    # the rule closes across a narrow extent that fits the hand (the score trades 4 cm of gripped width
    # against the 0.01 that a fully open pre-shape costs: wam_barrett takes this block fitted across 7.5 cm)
    assert grasp.width <= hand_capacity(scene.robot).max_opening
    assert grasp.width <= object_limits(scene).min_width + 0.04
    out = run_trial(scene, grasp.plan(), mode="floating")
    assert out.success, out
    assert out.lift_height > 0.05


def test_hand_capacity_is_measured_from_the_model(katana):
    cap = hand_capacity(katana)
    # katana fingers: the clear gap between the open pads' last 2 cm, measured on the model's own geometry
    # (hand.json's enclosed volume states it too); the drive's stall torque spread over the two coupled fingers,
    # at their tips (each fingertip's distance from its pivot)
    assert cap.max_opening == pytest.approx(np.ptp(katana.metadata.enclosed_volume.closing), abs=0.002)
    poses = katana.all_frame_poses(katana.theta_home)
    lever = np.linalg.norm(poses["katana_fingertip_1"][:3, 3] - poses["katana_r_finger"][:3, 3])
    assert cap.total_grip_force == pytest.approx(katana.metadata.drive.primary_stall / lever, rel=0.01)


def test_a_too_wide_object_is_reported_with_its_width(katana):
    scene = make_scene(
        "single",
        katana,
        seed=1001,
        object_class="plate",
    )
    lim = object_limits(scene)
    if lim.min_width > lim.max_opening:
        assert lim.too_wide
    assert lim.weight == pytest.approx(scene.objects[0].spec.mass * 9.81)


def test_primitive_samples_lie_on_the_surface():
    box = primitive_points(Primitive("box", (0.02, 0.03, 0.01)))
    assert np.abs(box).max(0) == pytest.approx([0.02, 0.03, 0.01])
    ball = primitive_points(Primitive("sphere", (0.03,), (0.1, 0.0, 0.0)))
    assert np.linalg.norm(ball - [0.1, 0, 0], axis=1) == pytest.approx(0.03)


def test_the_benchmark_aggregates_and_resumes(tmp_path):
    out = tmp_path / "cal.json"
    cmd = [sys.executable, "-m", "benchmarks.harness_calibration", "--robot", "katana_gripper", "--poses", "1",
           "--classes", "block,coil_of_wire", "--modes", "floating", "--source", "rule", "--out", str(out)]  # fmt: skip
    root = Path(__file__).resolve().parents[1]
    subprocess.run(cmd, cwd=root, check=True, capture_output=True)
    payload = json.loads(out.read_text())
    assert set(payload["per_class"]) == {"block", "coil_of_wire"}
    assert payload["per_class"]["block"]["floating"]["successes"] == 1
    assert "coil_of_wire" in payload["excluded"] and "too wide" in payload["excluded"]["coil_of_wire"]
    assert payload["overall"]["floating"]["trials"] == 1
    assert "| block |" in payload["table_markdown"]
    log = out.with_suffix(".trials.jsonl")
    n = len(log.read_text().splitlines())
    # a rerun resumes: nothing new to run (the same command line, its main called here: no second start-up)
    from benchmarks.harness_calibration import main

    assert main(cmd[3:]) == 0
    assert len(log.read_text().splitlines()) == n == 2
    assert json.loads(out.read_text())["overall"] == payload["overall"]


def test_the_tripod_spaces_the_barrett_fingertips_evenly(wam, katana):
    from kinematics import tripod_spread

    spread = tripod_spread(wam)
    # the BarrettHand's spread turns fingers 1 and 2; near pi/3 the three fingertips are 120 degrees apart
    assert spread == pytest.approx(np.pi / 3, abs=0.1)
    th = wam.theta_home.copy()
    th[wam.n_arm :] = [spread, 0.0, 0.0, 0.0]  # spread, the three flexes open (flat)
    T_inv = np.linalg.inv(wam.hand_pose(th))
    tips = wam.fingertip_positions(th) @ T_inv[:3, :3].T + T_inv[:3, 3]  # hand frame: x = approach
    ang = np.sort(np.degrees(np.arctan2(tips[:, 2], tips[:, 1])))
    gaps = np.diff(np.r_[ang, ang[0] + 360.0])
    assert gaps.min() > 110.0, gaps
    assert tripod_spread(katana) is None  # two jaws on one closing dof: no tripod


def test_a_wide_round_object_is_enclosed_by_the_tripod_and_lifts(wam):
    # a stack of 3-5 plates 19-24 cm across: the pinch (fingers 1 and 2 side by side) did not lift this one
    scene = make_scene("single", wam, seed=10000, object_class="plate_bundle")
    grasp = ideal_grasp(scene)
    assert grasp.preshape.startswith("tripod")
    assert grasp.width > TRIPOD_WIDTH * hand_capacity(wam).max_opening
    assert grasp.theta[wam.n_arm] == pytest.approx(np.pi / 3, abs=0.1)  # the spread dof goes with the plan
    out = run_trial(scene, grasp.plan(), mode="floating")
    assert out.success, out
