"""The harness: scripted grasps that must lift, grasps that must fail, determinism."""

from __future__ import annotations

import pytest

from sim.harness import run_disturbance_trial, run_trial
from sim.objects import Primitive, finish_object
from sim.scene import make_scene
from sim.scripted import top_down_grasp

HEIGHT = {"wam_barrett": 0.05, "katana_gripper": 0.01}  # hand centre above the block centre


def _block_grasp(scene, above: float, dx: float = 0.0):
    return top_down_grasp(scene, above, dx)


@pytest.fixture(scope="module", params=["katana_gripper", "wam_barrett"])
def block_scene(request):
    from kinematics import load_robot

    return make_scene("single", load_robot(request.param), seed=3, object_class="block")


@pytest.mark.parametrize("mode", ["floating", "arm"])
def test_a_scripted_good_grasp_of_a_block_lifts_it(block_scene, mode, tmp_path):
    theta = _block_grasp(block_scene, HEIGHT[block_scene.robot.name])
    out = run_trial(block_scene, theta, mode=mode, strip_path=tmp_path / "strip.png")
    assert out.success and out.strict_success, out
    assert out.lift_height > 0.08 and out.failure_reason is None
    assert len(out.contacts) >= 2 and all(c.normal_force > 0 for c in out.contacts)
    assert (tmp_path / "strip.png").stat().st_size > 1000


def test_closing_on_air_is_not_lifted(block_scene):
    theta = _block_grasp(block_scene, 0.25)  # 25 cm above the block
    out = run_trial(block_scene, theta, mode="floating")
    assert not out.success and out.failure_reason == "not_lifted" and out.contacts == []


def test_an_object_too_heavy_for_the_friction_drops_or_slips(wam):
    heavy = finish_object("object_0", "block", [Primitive("box", (0.06, 0.028, 0.03))], mass=1.0, friction=0.05)
    scene = make_scene("single", wam, seed=3, mesh_object=heavy)
    out = run_trial(scene, _block_grasp(scene, HEIGHT["wam_barrett"]), mode="floating")
    assert not out.success
    assert out.failure_reason in ("dropped", "slipped", "not_lifted")
    assert out.lift_height < 0.05


def test_same_seed_same_outcome(block_scene):
    theta = _block_grasp(block_scene, HEIGHT[block_scene.robot.name], dx=0.01)
    a, b = run_trial(block_scene, theta, mode="floating"), run_trial(block_scene, theta, mode="floating")
    assert a.lift_height == b.lift_height and a.slip_rotation_deg == b.slip_rotation_deg


def test_arm_mode_reports_unreachable_and_approach_collision(wam):
    scene = make_scene("single", wam, seed=3, object_class="block")
    theta = wam.theta_home.copy()
    theta[0] = 10.0  # outside the joint limits
    assert run_trial(scene, theta, mode="arm").failure_reason == "unreachable"
    # a grasp whose hand centre sits 3 cm inside the table: the arm hits the table on the approach
    theta = _block_grasp(scene, -0.09)
    out = run_trial(scene, theta, mode="arm")
    assert not out.success and out.failure_reason in ("approach_collision", "not_lifted", "slipped", "dropped")


def test_disturbance_protocol_holds_a_good_grasp(block_scene):
    res = run_disturbance_trial(block_scene, _block_grasp(block_scene, HEIGHT[block_scene.robot.name]))
    assert set(res.per_direction) == {"+x", "-x", "+y", "-y", "+z", "-z"}
    assert res.success
