"""The harness: scripted grasps that must lift, grasps that must fail for the right reason, the plan executed
as given (no re-solving), the Cartesian approach tracked by mink, the guard, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt import GraspPlan
from kinematics import load_robot, solve_ik
from robots import robot_names
from sim.diffik import ArmDiffIK, PoseLine, arm_only_xml, interpolate_pose
from sim.episode import run_episode
from sim.errors import SimError
from sim.execute_arm import ArmExecutor
from sim.grasp_family import GRASP_FAMILIES
from sim.harness import FAILURE_REASONS, TrialConfig, TrialOutcome, run_disturbance_trial, run_trial
from sim.objects import Primitive, finish_object
from sim.scene import make_scene
from sim.scripted import plan_from_theta, top_down_grasp, top_down_plan
from sim.trial import TrialRun, pose_error, smoothstep

HEIGHT = {"wam_barrett": 0.0, "katana_gripper": 0.01}  # hand centre above the block centre


@pytest.fixture(scope="module")
def katana_block():
    return make_scene("single", load_robot("katana_gripper"), seed=3, object_class="block")


@pytest.fixture(scope="module")
def wam_block():
    return make_scene("single", load_robot("wam_barrett"), seed=3, object_class="block")


@pytest.mark.parametrize("robot", robot_names())
@pytest.mark.parametrize("mode", ["floating", "arm"])
def test_a_scripted_good_grasp_of_a_block_lifts_it(robot, mode, tmp_path):
    scene = make_scene("single", load_robot(robot), seed=3, object_class="block")
    out = run_trial(scene, top_down_plan(scene, HEIGHT[robot]), mode=mode, strip_path=tmp_path / "strip.png")
    assert out.success and out.strict_success, out
    assert out.lift_height > 0.08 and out.failure_reason is None
    assert len(out.contacts) >= 2 and all(c.normal_force > 0 for c in out.contacts)
    assert out.grasp_family == out.as_dict()["grasp_family"] == "enclose"  # from above, across the block's width
    assert (tmp_path / "strip.png").stat().st_size > 1000
    # nothing in the way: the whole approach ran and the hand ended where the plan put it
    assert out.approach_fraction == 1.0 and not out.guard_stopped
    assert out.hand_position_error < 2e-3 and out.hand_rotation_error_deg < 1.0


def test_closing_on_air_is_not_lifted(katana_block):
    out = run_trial(katana_block, top_down_plan(katana_block, 0.10), mode="floating")  # 10 cm above the block
    assert not out.success and out.failure_reason == "not_lifted" and out.contacts == []
    assert out.grasp_family == "none"  # closed, touching nothing
    assert out.object_displacement_before_close < 1e-3


def test_an_object_too_heavy_for_the_friction_is_not_held(katana_block):
    heavy = finish_object("object_0", "block", [Primitive("box", (0.06, 0.028, 0.03))], mass=1.0, friction=0.05)
    scene = make_scene("single", katana_block.robot, seed=3, mesh_object=heavy)
    out = run_trial(scene, top_down_plan(scene, HEIGHT["katana_gripper"]), mode="floating")
    assert not out.success
    assert out.failure_reason in ("dropped", "slipped", "not_lifted")
    assert out.lift_height < 0.05


def test_same_seed_same_outcome(katana_block):
    plan = top_down_plan(katana_block, HEIGHT["katana_gripper"], dx=0.01)
    for mode in ("floating", "arm"):
        a, b = run_trial(katana_block, plan, mode=mode), run_trial(katana_block, plan, mode=mode)
        assert a.lift_height == b.lift_height and a.slip_rotation_deg == b.slip_rotation_deg
        assert a.hand_position_error == b.hand_position_error


def test_an_episode_records_the_executed_grasps_family():
    """A planned grasp (any method) executed in arm mode: its record names the family the harness saw."""
    ep = run_episode("katana_gripper", "single", 3, method="geometric", object_class="block")
    assert ep.outcome is not None, ep.result.reason
    row = ep.record()
    assert row["grasp_family"] == ep.outcome.grasp_family
    assert row["grasp_family"] in GRASP_FAMILIES


# ---------------------------------------------------------------------------- the plan, as given
def test_run_trial_refuses_anything_but_a_plan(katana_block):
    theta = top_down_grasp(katana_block, 0.01)
    with pytest.raises(SimError, match="plan_from_theta"):
        run_trial(katana_block, theta)
    with pytest.raises(SimError, match="no plan"):
        run_trial(katana_block, None)
    plan = plan_from_theta(katana_block.robot, theta)
    wrong_pose = GraspPlan(plan.theta, plan.theta_pregrasp, plan.path, np.eye(4))
    with pytest.raises(SimError, match="transform_hand_to_world"):
        run_trial(katana_block, wrong_pose)
    with pytest.raises(SimError, match="mode"):
        run_trial(katana_block, plan, mode="teleport")
    elsewhere = GraspPlan(
        plan.theta, plan.theta_pregrasp, np.vstack([plan.path[0] + 0.3, plan.path]), plan.transform_hand_to_world
    )
    with pytest.raises(SimError, match="home"):
        run_trial(katana_block, elsewhere, mode="arm")


def test_the_harness_executes_the_plans_pre_grasp_and_path(katana_block):
    """A plan whose path detours through a waypoint is followed through it: the reach passes the detour."""
    robot = katana_block.robot
    plan = top_down_plan(katana_block, HEIGHT["katana_gripper"])
    detour = plan.path[0] + 0.5 * (plan.path[1] - plan.path[0])
    detour[0] += 0.6  # swing the base joint out and back
    via = GraspPlan(
        plan.theta, plan.theta_pregrasp, np.vstack([plan.path[0], detour, plan.path[1]]), plan.transform_hand_to_world
    )
    run = TrialRun(katana_block, "arm", TrialConfig(), None)
    ex = ArmExecutor()
    seen = []
    step = run.step

    def spy(n=1, watch=None):
        step(n, watch)
        seen.append(run.arm_q()[0])

    run.step = spy
    assert ex.reach(run, via) is None
    assert max(seen) > detour[0] - 0.05  # it went through the detour
    assert np.abs(run.arm_q() - plan.theta_pregrasp[: robot.n_arm]).max() < 0.01  # and ended at the plan's pre-grasp


def test_arm_mode_reports_unreachable(wam_block):
    robot = wam_block.robot
    theta = robot.theta_home.copy()
    theta[0] = 10.0  # outside the joint limits
    T = robot.hand_pose(theta)
    plan = GraspPlan(theta, theta, np.stack([robot.theta_home[: robot.n_arm], theta[: robot.n_arm]]), T)
    out = run_trial(wam_block, plan, mode="arm")
    assert out.failure_reason == "unreachable" and np.isnan(out.hand_position_error)
    assert out.grasp_family == ""  # the hand never closed


def test_a_reach_through_the_table_is_an_approach_collision(katana_block):
    """The plan itself collides (its path dips the hand under the table top): ``approach_collision``."""
    robot = katana_block.robot
    plan = top_down_plan(katana_block, HEIGHT["katana_gripper"])
    T_low = plan.transform_hand_to_world.copy()
    T_low[:3, 3] += [0.05, 0.0, -0.06]  # 6 cm down and to the side: through the table top
    low = solve_ik(robot, T_low, theta_init=plan.theta, position_tolerance=2e-3, rotation_weight=0.3)
    path = np.vstack([plan.path[0], low.theta[: robot.n_arm], plan.path[1]])
    out = run_trial(katana_block, GraspPlan(plan.theta, plan.theta_pregrasp, path, plan.transform_hand_to_world))
    assert out.failure_reason == "approach_collision"
    assert any(other == "table" for _, other in out.arm_contacts), out.arm_contacts


# ---------------------------------------------------------------------------- the approach
@pytest.mark.parametrize("mode", ["floating", "arm"])
def test_the_guard_stops_on_a_finger_contact_and_it_is_not_a_collision(katana_block, mode):
    """The fingertips reach the table 2 cm before the planned grasp: the guarded approach stops there (a finger
    contact), the shortfall is the reported pose error, and nothing counts as a collision."""
    out = run_trial(katana_block, top_down_plan(katana_block, -0.04), mode=mode)  # open tips 6 mm past the centre
    assert out.guard_stopped and out.approach_fraction < 1.0
    assert out.failure_reason != "approach_collision" and out.arm_contacts == []
    assert 0.012 < out.hand_position_error < 0.03, out.hand_position_error


def test_the_arm_approach_is_a_straight_line_of_the_hand(katana_block):
    robot = katana_block.robot
    plan = top_down_plan(katana_block, 0.06)  # stops 5 cm above the block: no contact on the way
    run = TrialRun(katana_block, "arm", TrialConfig(), None)
    ex = ArmExecutor()
    assert ex.reach(run, plan) is None
    end = ex.approach(run, plan)
    assert end.fraction == 1.0 and not end.guard_stopped
    p0, p1 = robot.hand_pose(plan.theta_pregrasp)[:3, 3], plan.transform_hand_to_world[:3, 3]
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    off_line = [np.linalg.norm((p - p0) - ((p - p0) @ u) * u) for p in ex.approach_trace]
    assert max(off_line) < 2e-3, max(off_line)
    assert np.linalg.norm(run.hand_pose()[:3, 3] - p1) < 1e-3  # after the settle


def test_the_pose_line_is_a_segment_and_a_slerp():
    from scipy.spatial.transform import Rotation, Slerp

    rng = np.random.default_rng(1)
    T_a, T_b = np.eye(4), np.eye(4)
    R = Rotation.random(2, random_state=rng)
    T_a[:3, :3], T_b[:3, :3] = R[0].as_matrix(), R[1].as_matrix()
    T_a[:3, 3], T_b[:3, 3] = rng.normal(size=3), rng.normal(size=3)
    line = PoseLine(T_a, T_b)
    assert np.allclose(line.at(0.0), T_a) and np.allclose(line.at(1.0), T_b)
    for s in (0.25, 0.5, 0.8):
        assert np.allclose(line.at(s)[:3, :3], Slerp([0, 1], R)([s]).as_matrix()[0], atol=1e-12)
        assert np.allclose(line.at(s)[:3, 3], (1 - s) * T_a[:3, 3] + s * T_b[:3, 3])


@pytest.mark.parametrize("name", robot_names())
def test_the_ik_model_is_the_robot_arm(name):
    """The mink model (the robot's file without the hand joints) has the robot's arm forward kinematics and
    joint limits."""
    import mujoco

    robot = load_robot(name)
    T_base = np.eye(4)
    T_base[:3, 3] = [-0.3, 0.1, -0.2]
    robot.set_base(T_base)
    model = mujoco.MjModel.from_xml_string(arm_only_xml(robot, T_base))
    assert model.nv == robot.n_arm
    lo = np.array([model.joint(j).range[0] for j in robot.metadata.arm_joints])
    hi = np.array([model.joint(j).range[1] for j in robot.metadata.arm_joints])
    assert np.allclose(lo, robot.limits.lower[: robot.n_arm]) and np.allclose(hi, robot.limits.upper[: robot.n_arm])
    ik = ArmDiffIK(robot, T_base, max_joint_speed=1.5)
    rng = np.random.default_rng(0)
    for theta in robot.random_theta(rng, 5):
        ik.reset(theta[: robot.n_arm])
        assert np.allclose(ik.hand_pose(), robot.hand_pose(theta), atol=1e-9)


def test_mink_tracks_a_line_and_ends_on_the_planned_joints(wam_block):
    robot = wam_block.robot
    plan = top_down_plan(wam_block, 0.03)
    ik = ArmDiffIK(robot, robot.transform_base_to_world, max_joint_speed=1.5)
    ik.reset(plan.theta_pregrasp[: robot.n_arm], q_posture=plan.theta[: robot.n_arm])
    T0, T1 = robot.hand_pose(plan.theta_pregrasp), plan.transform_hand_to_world
    for k in range(60):
        s = smoothstep(min(1.0, (k + 1) / 50))
        q = ik.step(interpolate_pose(T0, T1, s), 0.01)
        dp, dr = pose_error(ik.hand_pose(), interpolate_pose(T0, T1, s))
        assert dp < 2e-3 and dr < 0.5
        assert robot.limits.contains(np.r_[q, plan.theta[robot.n_arm :]], tol=1e-6)
    assert np.abs(q - plan.theta[: robot.n_arm]).max() < 1e-3


# ---------------------------------------------------------------------------- pushed away
@pytest.mark.parametrize("mode", ["floating", "arm"])
def test_a_block_shoved_along_the_table_is_pushed_away_not_not_lifted(wam_block, mode):
    """A fist (fingers fully flexed) comes from the side, slightly downwards, its hand centre planned 6 cm
    past the block's centre, with the guard lifted: the hand shoves the block along the table before it
    closes (on nothing). That is ``pushed_away`` (moved more than 2 cm before closing), not ``not_lifted``."""
    robot = wam_block.robot
    T_o = wam_block.objects[0].transform_object_to_world
    a = np.array([0.0, 1.0, -0.2]) / np.linalg.norm([0.0, 1.0, -0.2])
    c = np.cross(a, [0.0, 0.0, 1.0])
    c /= np.linalg.norm(c)
    T = np.eye(4)
    T[:3, :3] = np.c_[a, c, np.cross(a, c)]
    T[:3, 3] = T_o[:3, 3] + 0.06 * a
    fist = [0.0, 2.44, 2.44, 2.44]
    ik = solve_ik(robot, T, hand=fist, seed=0)
    assert ik.success
    out = run_trial(wam_block, plan_from_theta(robot, ik.theta), mode=mode, config=TrialConfig(guard_force=1e3))
    assert out.object_displacement_before_close > 0.03, out
    assert out.failure_reason == "pushed_away" and "before closing" in out.detail, out
    assert out.lift_height < 0.02


def test_failure_reasons_are_validated():
    assert "pushed_away" in FAILURE_REASONS and "not_lifted" in FAILURE_REASONS
    with pytest.raises(SimError, match="unknown failure reason"):
        TrialOutcome(False, False, "exploded", 0.0, 0.0, 0.0)
    with pytest.raises(SimError, match="no failure reason"):
        TrialOutcome(True, True, "dropped", 0.1, 0.0, 0.0)
    with pytest.raises(SimError, match="positive"):
        TrialConfig(guard_force=0.0).validate()


def test_disturbance_protocol_holds_a_good_grasp(katana_block):
    res = run_disturbance_trial(katana_block, top_down_plan(katana_block, HEIGHT["katana_gripper"]))
    assert set(res.per_direction) == {"+x", "-x", "+y", "-y", "+z", "-z"}
    assert res.success
