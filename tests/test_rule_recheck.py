"""The rule's re-check of a moved grasp (``section_grasps.recheck_at``) and its use as a refinement's row test."""

import numpy as np
import pytest

from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps
from grasp_opt.methods.section_grasps import PointObject, recheck_at, section_grasps
from kinematics import load_robot


def _cylinder_points(radius: float, height: float, step: float = 0.003) -> np.ndarray:
    pts = []
    for z in np.arange(0.0, height + 1e-9, step):
        n = max(8, int(2 * np.pi * radius / step))
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        pts.append(np.stack([radius * np.cos(a), radius * np.sin(a), np.full(n, z)], axis=1))
    for r in np.arange(0.0, radius + 1e-9, step):
        n = max(1, int(2 * np.pi * r / step))
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        pts.append(np.stack([r * np.cos(a), r * np.sin(a), np.full(n, height)], axis=1))
    return np.vstack(pts) + [0.5, 0.0, 0.0]


@pytest.fixture(scope="module")
def grasp():
    robot = load_robot("wam_barrett")
    grasps = section_grasps(robot, PointObject.from_points(_cylinder_points(0.035, 0.08)), 0.5)
    pinches = [g for g in grasps if not g.tripod]
    assert pinches
    return robot, pinches[0]


def test_the_grasp_at_its_own_pose_passes_every_check(grasp):
    robot, g = grasp
    assert recheck_at(robot, g, g.T, 0.0, 0.5, 0.0, arm_slack_m=0.0, closure_required=True) is None


def test_a_move_across_the_closing_axis_grows_the_arm_and_fails_its_slack(grasp):
    robot, g = grasp
    T = g.T.copy()
    T[:3, 3] += 0.015 * T[:3, 2]  # across the closing axis, level: the contacts' middle leaves the centre of mass
    why = recheck_at(robot, g, T, 0.0, 0.5, None, arm_slack_m=0.004)
    assert why is not None and "torque arm" in why
    assert recheck_at(robot, g, T, 0.0, 0.5, None, arm_slack_m=0.05) is None


def test_a_support_offset_is_undone_before_the_check(grasp):
    robot, g = grasp
    T = g.T.copy()
    T[2, 3] += 0.3  # the same grasp of the same object on a support 30 cm up
    assert recheck_at(robot, g, T, 0.3, 0.5, 0.0, arm_slack_m=0.0, closure_required=True) is None


def test_a_pose_off_the_object_fails_the_closure_only_where_it_is_required(grasp):
    robot, g = grasp
    T = g.T.copy()
    T[:3, 3] += [0.0, 0.3, 0.0]  # 30 cm aside: the fingers close on nothing
    why = recheck_at(robot, g, T, 0.0, 0.5, None, arm_slack_m=0.004, closure_required=True)
    assert why is not None and "closure" in why
    assert recheck_at(robot, g, T, 0.0, 0.5, None, arm_slack_m=0.004, closure_required=False) is None


def test_the_method_gives_refinement_the_check_only_when_asked():
    """Any re-check set gives refinement the rule's test of a moved row, for every hand or, with
    ``rule_recheck_scope`` "pinch" (the default, with ``rule_closure_required``), only for a hand without a tripod
    table (the Katana's jaw, not the BarrettHand)."""
    katana, wam = load_robot("katana_gripper"), load_robot("wam_barrett")
    assert GeometricGrasps()._rechecks(katana) and not GeometricGrasps()._rechecks(wam)
    assert not GeometricGrasps(GeometricConfig(rule_closure_required=False))._rechecks(katana)
    assert GeometricGrasps(GeometricConfig(rule_arm_slack=0.004, rule_recheck_scope="all"))._rechecks(wam)
    assert GeometricGrasps(GeometricConfig(rule_closure_required=True))._rechecks(katana)
    pinch = GeometricGrasps(GeometricConfig(rule_closure_required=True, rule_recheck_scope="pinch"))
    assert pinch._rechecks(katana) and not pinch._rechecks(wam)
    with pytest.raises(PlannerInputError, match="rule_recheck_scope"):
        GeometricConfig(rule_recheck_scope="tripod")


def test_a_rise_beyond_the_slack_fails_and_a_descent_does_not(grasp):
    """The rise slack bounds the hand's move up from the rule's grasp; a move down is left to the other checks."""
    robot, g = grasp
    T = g.T.copy()
    T[2, 3] += 0.006
    why = recheck_at(robot, g, T, 0.0, 0.5, None, closure_required=False, rise_slack_m=0.003)
    assert why is not None and "above the rule's" in why
    assert recheck_at(robot, g, T, 0.0, 0.5, None, closure_required=False, rise_slack_m=0.01) is None
    T[2, 3] -= 0.012
    assert recheck_at(robot, g, T, 0.0, 0.5, None, closure_required=False, rise_slack_m=0.0) is None
    assert recheck_at(robot, g, g.T, 0.0, 0.5, None, rise_slack_m=0.0) is None


def test_the_rise_slack_alone_gives_refinement_the_check_and_is_validated():
    katana = load_robot("katana_gripper")
    cfg = GeometricConfig(rule_closure_required=False, rule_rise_slack=0.003)
    assert GeometricGrasps(cfg)._rechecks(katana)
    for bad in (-0.001, 0.2, True, "3 mm"):
        with pytest.raises(PlannerInputError, match="rule_rise_slack"):
            GeometricConfig(rule_rise_slack=bad)
