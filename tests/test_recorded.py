"""The planner on recorded observations (tests/data/recorded/: simulated scenes of both robots written to
``.npz``), without the simulator: plans of the ``geometric`` and ``paper`` methods are feasible, within the
limits, on the target, reach their pre-grasp, and are the same for the same seed; a process where MuJoCo,
mink and ``sim`` cannot be imported plans on one; and (the one test here that builds a scene) a recording is
still what the simulator gives."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from grasp_opt import GraspPlanner
from grasp_opt.methods.clearance import clearance_checker
from grasp_opt.perception.cloud import denoised_points
from grasp_opt.score.features import feature_names

RECORDED = Path(__file__).resolve().parent / "data" / "recorded"
INDEX = json.loads((RECORDED / "recorded.json").read_text())
#: (recorded observation, method): both methods on a single object of the Katana and on the WAM's clutter
CASES = [
    ("katana_single_block_2", "geometric"),
    ("katana_single_block_2", "paper"),
    ("wam_clutter_kitchen_2", "geometric"),
    ("wam_clutter_kitchen_2", "paper"),
]
#: the plans made again by a new planner: one of each robot and method
REPEATED = [("katana_single_block_2", "geometric"), ("wam_clutter_kitchen_2", "paper")]
SEED = 5


def test_the_recorded_observations_are_what_the_index_says(recorded):
    assert {e["robot"] for e in INDEX.values()} == {"katana_gripper", "wam_barrett"}
    assert any(e["objects"] > 1 for e in INDEX.values())  # a clutter scene among them
    for name, entry in INDEX.items():
        path = RECORDED / f"{name}.npz"
        assert path.stat().st_size < 300_000, f"{path.name} is {path.stat().st_size} bytes"
        robot, obs, _ = recorded(name)
        assert robot.name == entry["robot"]
        np.testing.assert_allclose(robot.transform_base_to_world, entry["transform_base_to_world"])
        assert obs.depth is not None and obs.rgb is not None and obs.mask is not None
        assert int(obs.mask.sum()) == entry["target_pixels"] > 50
        assert len(obs.target_points()) > 50 and obs.n_points > 20_000


@pytest.mark.parametrize(("name", "method"), CASES)
def test_the_plan_is_on_the_target_within_the_limits_and_clear(recorded_plan, name, method):
    robot, obs, _, res = recorded_plan(name, method, SEED)
    assert res.ok, res.reason
    assert res.method == method
    assert robot.limits.contains(res.theta)
    centre = res.transform_hand_to_world[:3, 3]
    np.testing.assert_allclose(robot.hand_pose(res.theta), res.transform_hand_to_world, atol=1e-9)
    assert np.min(np.linalg.norm(obs.target_points() - centre, axis=1)) < 0.03  # the hand is at the target
    assert not clearance_checker(robot, denoised_points(obs)).check(res.theta).in_collision
    assert res.path.ndim == 2 and len(res.path) >= 2 and res.path.shape[1] == robot.n_arm
    np.testing.assert_allclose(res.path[0], robot.theta_home[: robot.n_arm], atol=1e-9)  # from home
    np.testing.assert_allclose(res.path[-1], res.theta_pregrasp[: robot.n_arm])  # to the pre-grasp
    assert set(res.features) == set(feature_names(len(robot.metadata.closing_directions)))
    assert res.score == pytest.approx(res.log_p_cloud + res.log_p_image)
    stages = {"candidates", "sampling", "features", "score"} if method == "paper" else {"candidates", "features"}
    assert stages <= set(res.timings)


@pytest.mark.parametrize(("name", "method"), REPEATED)
def test_the_same_seed_gives_the_same_plan(recorded_plan, name, method):
    robot, obs, _, res = recorded_plan(name, method, SEED)
    again = GraspPlanner(robot).plan(obs, seed=SEED, method=method)  # a new planner: nothing carried over
    np.testing.assert_array_equal(again.theta, res.theta)
    np.testing.assert_array_equal(again.path, res.path)
    assert again.score == res.score


PLAN_WITHOUT_SIMULATOR = """
BLOCKED.add("sim")
import json

import numpy as np

from grasp_opt import GraspPlanner, Observation
from kinematics import load_robot

entry = json.loads(open(sys.argv[1] + "/recorded.json").read())[sys.argv[2]]
robot = load_robot(entry["robot"]).placed(np.array(entry["transform_base_to_world"]))
obs = Observation.load(sys.argv[1] + "/" + sys.argv[2] + ".npz")
res = GraspPlanner(robot).plan(obs, seed=5, method="paper")  # the plan test_recorded.py makes here too
loaded = sorted(m for m in sys.modules if m.split(".")[0] in BLOCKED)
try:
    import mujoco  # noqa: F401
    blocked = False
except ModuleNotFoundError:
    blocked = True
print(json.dumps({"status": res.status, "reason": res.reason, "theta": res.theta.tolist(), "loaded": loaded,
                  "blocked": blocked}))
"""


def test_the_planner_plans_on_a_recording_where_no_simulator_can_be_imported(recorded_plan, block_simulator):
    env = dict(os.environ)
    env.pop("MUJOCO_GL", None)
    run = subprocess.run(
        [sys.executable, "-c", block_simulator + PLAN_WITHOUT_SIMULATOR, str(RECORDED), "katana_single_block_2"],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["status"] == "ok", out["reason"]
    assert out["loaded"] == [] and out["blocked"]  # nothing of the simulator, which could not be imported
    np.testing.assert_array_equal(out["theta"], recorded_plan("katana_single_block_2", "paper", 5)[3].theta)


def test_a_recording_is_what_the_simulator_gives_today():
    """The simulator's side (the one test here that builds a scene): make_fixtures.py records the Katana's block
    again, and it equals the committed file; where a change to the scenes or sensors makes it differ, rerun
    ``python tests/data/recorded/make_fixtures.py``."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_fixtures", RECORDED / "make_fixtures.py")
    make_fixtures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_fixtures)
    name = "katana_single_block_2"
    obs, entry = make_fixtures.record(*make_fixtures.FIXTURES[name])
    assert entry == INDEX[name]
    with np.load(RECORDED / f"{name}.npz") as committed:
        for key in committed.files:
            np.testing.assert_array_equal(getattr(obs, key), committed[key], err_msg=f"{name}: {key}")
