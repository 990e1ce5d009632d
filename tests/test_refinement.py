"""The refinement method: solves are data, refined rows pass the exact checks and score better than their
seeds, a failed solve keeps its seed, the problem is built once per robot, and a time budget is kept."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_opt import GraspPlanner
from grasp_opt.methods import RefinedSampling, get_method, method_names
from grasp_opt.refine import Neighbourhood, refinement_problem
from grasp_opt.score.features import compute_features
from robots import robot_names
from sim.scene import make_scene


@pytest.fixture(scope="module", params=robot_names())
def refined(request):
    from kinematics import load_robot

    robot = load_robot(request.param)
    scene = make_scene("single", robot, seed=4, object_class="mug" if robot.metadata.orients_freely else "block")
    obs, _ = scene.observe()
    planner = GraspPlanner(scene.robot)
    seeds = planner.score(obs, seed=3, budget=60, method="paper")
    scored = planner.score(obs, seed=3, budget=60, method=RefinedSampling(n_seeds=3))
    return scene.robot, planner, obs, seeds, scored


def test_registered_by_name():
    assert "paper_refined" in method_names()
    assert isinstance(get_method("paper_refined"), RefinedSampling)


def test_solves_are_data_and_refined_rows_are_valid_and_better(refined):
    robot, planner, obs, seeds, scored = refined
    report = scored.diagnostics["refinement"]
    assert len(report) == min(3, len(seeds)) and len(scored) == len(seeds)
    ctx = scored.context
    for e in report:
        assert {"status", "success", "iterations", "time_s", "decision", "score_seed"} <= set(e)
        assert 0 <= e["iterations"] <= 30 and e["time_s"] > 0
        i = e["row"]
        if e["decision"] == "accepted":
            assert scored.score[i] == pytest.approx(e["score_refined"]) and e["score_refined"] > e["score_seed"]
            th = scored.theta[i]
            assert robot.limits.contains(th, tol=1e-6)
            assert not ctx.checker.check(th).in_collision and not ctx.checker.check_self(th).in_collision
            T = robot.hand_pose(th)
            F = compute_features(ctx.cloud.index, T[None, :3, 3], T[None, :3, :3], robot.closing_directions(th)[None],
                                 ctx.hand, robot.fingertip_positions(th)[None])  # fmt: skip
            np.testing.assert_allclose(scored.features[i], F[0])  # the exact features, not the smooth ones
        else:  # the seed is kept, unchanged
            np.testing.assert_array_equal(scored.theta[i], seeds.theta[i])
            assert scored.score[i] == seeds.score[i]
    assert "refinement" in ctx.timings


def test_failed_solve_reports_its_status_and_keeps_the_seed(refined):
    robot, planner, obs, seeds, scored = refined
    problem = refinement_problem(robot)
    i = int(seeds.order()[0])
    th, c = seeds.theta[i], seeds.transform_hand_to_world[i][:3, 3]
    ctx = seeds.context
    nb = Neighbourhood.around(ctx.cloud.index, c, ctx.hand.hand_radius, problem.sphere_centres_world(robot, th),
                              problem.sizes)  # fmt: skip
    nb.fine[:] = np.nan  # an invalid number in the problem data
    out = problem.solve(robot, th, problem.parameters(robot, th, c, nb, np.ones(problem.n_features), 0.0))
    assert not out.success and out.status != "Solve_Succeeded"
    assert np.all(np.isfinite(out.theta))


def test_problem_is_built_once_per_robot_whatever_its_placement(refined):
    robot = refined[0]
    T = np.eye(4)
    T[:3, 3] = [0.2, -0.1, 0.0]
    assert refinement_problem(robot) is refinement_problem(robot.placed(T))


def test_time_budget_is_kept_and_pure_sampling_spends_it_sampling(refined):
    robot, planner, obs, seeds, scored = refined
    attempts = {}
    for budget in (0.2, 0.6):
        for method in (RefinedSampling(time_budget_s=budget), RefinedSampling(time_budget_s=budget, refine=False)):
            s = planner.score(obs, seed=1, method=method)
            spent = sum(s.context.timings.get(k, 0.0) for k in ("sampling", "features", "score", "refinement"))
            # one sampling round and one solve (<= 0.1 s) may run past the deadline; slack for a loaded machine
            assert spent < budget + 0.5
            assert ("refinement" in s.diagnostics) == method.refine
            attempts[budget, method.refine] = s.n_samples
            if method.refine:
                assert s.context.timings.get("refinement", 0.0) > 0.0
    assert attempts[0.6, False] > attempts[0.2, False]  # more time, more samples
    # refinement takes its time from sampling: never more samples (sampling runs in rounds, so on a slow
    # machine both may stop after the same round; measured 48 and 48 once in CI)
    assert attempts[0.6, False] >= attempts[0.6, True]


def test_sampling_goes_on_past_its_share_until_it_has_seeds(refined):
    """Refinement needs a seed: where the sampling share kept fewer than ``min_seeds`` feasible samples,
    sampling goes on (up to the whole budget); with ``min_seeds=0`` it stops at its share."""
    from grasp_opt.methods.refinement import CHUNK

    robot, planner, obs, seeds, scored = refined
    kw = dict(n_seeds=0, time_budget_s=0.6, sampling_share=0.01)
    short = planner.score(obs, seed=1, method=RefinedSampling(min_seeds=0, **kw))
    wanting = planner.score(obs, seed=1, method=RefinedSampling(min_seeds=10**6, **kw))
    assert short.n_samples == CHUNK  # one round: 6 ms of sampling is spent by the first
    assert wanting.n_samples > short.n_samples
    assert wanting.context.timings["sampling"] > 0.4  # it sampled to (about) the end of its 0.6 s budget
    with pytest.raises(ValueError, match="min_seeds"):
        RefinedSampling(min_seeds=-1)


def test_five_dof_sampler_draws_approaches_the_arm_reaches(katana):
    """The Katana's approaches lie in its vertical plane through the hand centre, and far more samples pass IK
    than with unprojected approaches (the 5-dof arm cannot reach the others)."""
    from grasp_opt.methods.candidates import select_candidates
    from grasp_opt.methods.clearance import clearance_checker
    from grasp_opt.methods.sampler import SamplerConfig, sample_configurations
    from grasp_opt.perception.cloud import PreparedCloud
    from grasp_opt.score.image_term import ImageTerm

    scene = make_scene("single", katana, seed=6, object_class="block")
    obs, _ = scene.observe()
    r = scene.robot
    pc = PreparedCloud.from_observation(obs)
    checker = clearance_checker(r, pc.points)
    cands = select_candidates(pc, ImageTerm(obs, None), 6, np.random.default_rng(0))
    kept = {}
    for flag in (False, True):
        cfg = SamplerConfig(reachable_approach=flag)
        if hasattr(cfg, "fit_to_target"):  # the depth fit to the target section: not what this test is about
            cfg = dataclasses.replace(cfg, fit_to_target=False)
        kept[flag] = sample_configurations(r, pc.index, checker, cands, 48, np.random.default_rng(1), cfg)
    assert len(kept[True]) >= 2 * max(len(kept[False]), 1)
    z, o = r.transform_base_to_world[:3, 2], r.transform_base_to_world[:3, 3]
    for T in kept[True].transform_hand_to_world:
        n = np.cross(z, T[:3, 3] - o)
        assert abs(T[:3, 0] @ n / np.linalg.norm(n)) < np.sin(np.radians(20.5))
