"""A half-turn symmetric hand's grasp is reached as given or as its twin (``kinematics.solve_grasp_ik``), and the
``half_turn_symmetric`` field is checked against the fingertips when the robot loads."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

import robots
from kinematics import InputError, RobotModelError, grasp_poses, load_robot, solve_grasp_ik

POS_TOL, ROT_TOL = 0.005, np.radians(10.0)


@pytest.fixture(scope="module")
def katana():
    return load_robot("katana_gripper")


def _wrist_at(robot, roll: float) -> np.ndarray:
    theta = robot.theta_home.copy()
    theta[:5] = [0.3, 0.9, -1.2, -0.9, roll]  # a pose in front of the arm, the hand tilted down
    return theta


def test_the_half_turn_keeps_origin_and_approach_and_reverses_closing(katana):
    T = katana.hand_pose(_wrist_at(katana, 0.4))
    same, twin = grasp_poses(katana, T)
    np.testing.assert_allclose(same, T)
    np.testing.assert_allclose(twin[:3, 3], T[:3, 3])
    np.testing.assert_allclose(twin[:3, 0], T[:3, 0])
    np.testing.assert_allclose(twin[:3, 1], -T[:3, 1])
    np.testing.assert_allclose(katana.metadata.transform_half_turn(twin), T, atol=1e-12)


def test_the_katana_is_declared_symmetric_and_the_wam_is_not():
    assert load_robot("katana_gripper").metadata.half_turn_symmetric
    wam = load_robot("wam_barrett")
    assert not wam.metadata.half_turn_symmetric
    assert len(grasp_poses(wam, np.eye(4))) == 1


def test_a_grasp_in_the_wrist_rolls_gap_is_reached_as_its_twin(katana):
    """The Katana's wrist roll covers -171.5 to 164.5 degrees: a hand pose reached at roll 0 turned half a turn needs
    roll +-180, in the gap; the twin of that turned pose is the original, which IK reaches."""
    lo, hi = katana.limits.lower[4], katana.limits.upper[4]
    assert hi - lo < 2 * np.pi - np.radians(20)  # the gap this test is about
    T = katana.hand_pose(_wrist_at(katana, 0.0))
    turned = katana.metadata.transform_half_turn(T)
    assert solve_grasp_ik(katana, turned, katana.theta_home[5:], 0, POS_TOL, ROT_TOL, twins=False) is None
    got = solve_grasp_ik(katana, turned, katana.theta_home[5:], 0, POS_TOL, ROT_TOL)
    assert got is not None and got.twin
    np.testing.assert_allclose(got.transform_hand_to_world, T, atol=1e-12)
    reached = katana.hand_pose(got.theta)
    assert np.linalg.norm(reached[:3, 3] - T[:3, 3]) <= POS_TOL
    assert got.position_error <= POS_TOL and got.rotation_error <= ROT_TOL
    # a pose reached as given is kept as given
    kept = solve_grasp_ik(katana, T, katana.theta_home[5:], 0, POS_TOL, ROT_TOL)
    assert kept is not None and not kept.twin


@pytest.mark.parametrize(("pos", "rot"), [(0.0, 0.1), (0.005, -1.0), (float("nan"), 0.1), (True, 0.1)], ids=str)
def test_bad_tolerances_are_refused_by_name(katana, pos, rot):
    T = katana.hand_pose(_wrist_at(katana, 0.4))
    with pytest.raises(InputError, match="tolerance must be a positive number"):
        solve_grasp_ik(katana, T, katana.theta_home[5:], 0, pos, rot)


def test_a_hand_declared_symmetric_whose_fingers_are_not_is_refused(tmp_path):
    dst = tmp_path / "wam_copy"
    shutil.copytree(robots.robot_folder("wam_barrett"), dst)
    path = dst / "hand.json"
    raw = json.loads(path.read_text())
    raw["half_turn_symmetric"] = True
    path.write_text(json.dumps(raw))
    with pytest.raises(RobotModelError, match=r"field 'half_turn_symmetric' is true, but half a turn .* set it false"):
        load_robot(dst)
    raw["half_turn_symmetric"] = "yes"
    path.write_text(json.dumps(raw))
    with pytest.raises(RobotModelError, match=r"field 'half_turn_symmetric' must be true or false; got 'yes'"):
        load_robot(dst)


def test_geometric_reaches_a_rack_plate_only_through_the_twins(katana):
    """A plate standing in a rack faces the arm's side: the rule's pinches across it ask a wrist roll in the gap.
    With the twins ``geometric`` places rule rows, some of them twins whose pose as the rule oriented it IK does not
    reach (so without the twins those rows are lost: on this plate, every row)."""
    from benchmarks.table3 import VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE, rack_scene
    from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps
    from sim.episode import Episode, target_observation
    from sim.scene import make_scene

    seed = VALIDATION_RACK_SEED_BASE + 149
    base = make_scene("dishwasher", katana, seed=seed, kinds=VALIDATION_KINDS, mount_raise_m=0.0)
    scene = rack_scene(base, list(range(len(base.objects))), 0)
    obs, truth = scene.observe(seed=0)
    obs, seg = target_observation(obs, truth, "segmented")
    ep = Episode(scene, obs, truth, target_source="segmented", segmentation=seg)
    on = ep.planner().score(obs, seed, None, GeometricGrasps(GeometricConfig(half_turn_twins=True)))
    assert on.fallback is None and len(on) > 0
    assert on.diagnostics["half_turn_twins"] == len(on)
    robot = scene.robot
    for T, theta in zip(on.transform_hand_to_world, on.theta, strict=True):
        as_ruled = robot.metadata.transform_half_turn(T)  # the pose the rule asked for
        assert solve_grasp_ik(robot, as_ruled, theta[5:], seed, POS_TOL, ROT_TOL, twins=False) is None
