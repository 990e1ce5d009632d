"""The judge of JUDGE_VERSION 2: stiff contacts (no sinking), the hold's penetration, the robust (disturbed)
success, the grip-force override, and the Wilson intervals every table reports."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import load_robot
from sim.errors import SimError
from sim.execute_floating import FloatingExecutor
from sim.harness import TrialConfig, _execute, run_trial
from sim.physics import PhysicsConfig
from sim.scene import make_scene
from sim.scripted import top_down_plan
from sim.trial import DISTURBANCE_DIRECTIONS, JUDGE_VERSION, TrialOutcome, TrialRun, disturb
from sim.trial_log import aggregate, wilson


@pytest.fixture(scope="module")
def wam_block():
    scene = make_scene("single", load_robot("wam_barrett"), seed=3, object_class="block")
    return scene, top_down_plan(scene, 0.0)


def test_a_good_grasp_holds_through_the_disturbance_without_sinking(wam_block):
    scene, plan = wam_block
    out = run_trial(scene, plan, mode="floating")
    assert JUDGE_VERSION == 2
    assert out.success and out.robust_success, out.disturbance
    assert set(out.disturbance) == set(DISTURBANCE_DIRECTIONS)
    assert all(t < 0.05 and r < 15.0 for t, r in out.disturbance.values())
    assert 0.0 < out.hold_penetration <= 1e-3  # the judge's bar: a median penetration of at most 1 mm


def test_soft_contacts_let_the_fingers_sink_deeper():
    soft = PhysicsConfig(contact_solref=(0.02, 1.0), contact_solimp=(0.9, 0.95, 0.001, 0.5, 2.0))
    depth = {}
    for name, physics in (("soft", soft), ("stiff", PhysicsConfig())):
        scene = make_scene("single", load_robot("wam_barrett"), seed=3, object_class="block", physics=physics)
        depth[name] = run_trial(scene, top_down_plan(scene, 0.0), mode="floating", config=TrialConfig(disturb=False))
    assert depth["soft"].success and depth["stiff"].success
    assert depth["soft"].hold_penetration > 4 * depth["stiff"].hold_penetration


def test_without_the_disturbance_there_is_no_robust_success(wam_block):
    scene, plan = wam_block
    out = run_trial(scene, plan, mode="floating", config=TrialConfig(disturb=False))
    assert out.success and not out.robust_success and out.disturbance == {}


def test_the_disturbance_leaves_the_trial_where_the_hold_ended(wam_block):
    scene, plan = wam_block
    run = TrialRun(scene, "floating", TrialConfig(disturb=False), None)
    _execute(run, FloatingExecutor(), plan)
    before = run.data.qpos.copy()
    held, per = disturb(run)
    np.testing.assert_array_equal(run.data.qpos, before)
    assert held and len(per) == 6


def test_a_robust_success_must_be_a_success():
    with pytest.raises(SimError, match="robust"):
        TrialOutcome(False, False, "not_lifted", 0.0, 0.0, 0.0, robust_success=True)


@pytest.mark.parametrize("bad", [{"grip_force": -1.0}, {"grip_force": float("nan")}, {"disturb": 1}])
def test_trial_config_refuses_bad_judge_settings(bad):
    with pytest.raises(SimError):
        TrialConfig(**bad).validate()


@pytest.mark.parametrize(
    "bad",
    [
        {"contact_solref": (0.001, 1.0)},
        {"contact_solref": (0.004, 0.0)},
        {"contact_solimp": (0.95, 1.0, 0.001, 0.5, 2)},
    ],
)
def test_physics_refuses_contacts_mujoco_would_not_honour(bad):
    with pytest.raises(SimError, match="contact_sol"):
        PhysicsConfig(**bad).validate()


def test_every_geom_of_a_scene_gets_the_judges_contacts():
    scene = make_scene("single", load_robot("wam_barrett"), seed=3, object_class="block")
    m = scene.model("arm")
    cfg = PhysicsConfig()
    np.testing.assert_allclose(m.geom_solref, np.tile(cfg.contact_solref, (m.ngeom, 1)))
    np.testing.assert_allclose(m.geom_solimp, np.tile(cfg.contact_solimp, (m.ngeom, 1)))


def test_wilson_interval_against_known_values():
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson(19, 26)
    assert lo == pytest.approx(0.5383, abs=1e-3) and hi == pytest.approx(0.8637, abs=1e-3)
    lo, hi = wilson(5, 10)
    assert lo == pytest.approx(1 - hi)  # symmetric about one half
    assert all(np.isnan(wilson(0, 0)))


def test_aggregate_reports_lift_and_robust_success_with_intervals():
    rows = [
        {"prediction": True, "success": s, "strict_success": s, "robust_success": r}
        for s, r in [(True, True), (True, False), (False, False), (True, True)]
    ]
    agg = aggregate(rows)
    assert agg["success_rate"] == 0.75 and agg["robust_success_rate"] == 0.5
    assert agg["success_count"] == 3 and agg["robust_success_count"] == 2
    assert agg["success_rate_ci"] == list(wilson(3, 4)) and agg["robust_success_rate_ci"] == list(wilson(2, 4))
