"""Refinement: solves are data, refined rows pass the exact checks and score better than their seeds, a failed
solve keeps its seed, the problem is built once per robot, solves converge on training-class scenes, the same
input refines the same way, and any method's rows can be refined (``geometric_refined``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_opt import GraspPlanner
from grasp_opt.methods import get_method, method_names
from grasp_opt.refine import (
    CONVERGED_STATUSES,
    ContactSurface,
    RandomStepGeometric,
    RefineConfig,
    RefinedGeometric,
    RefinedSampling,
    refine,
    refinement_problem,
)
from grasp_opt.score.features import compute_features
from robots import robot_names
from sim.scene import make_scene

N_SEEDS = 4


@pytest.fixture(scope="module", params=robot_names())
def refined(request):
    from kinematics import load_robot

    robot = load_robot(request.param)
    scene = make_scene("single", robot, seed=4, object_class="block")
    obs, _ = scene.observe()
    planner = GraspPlanner(scene.robot)
    seeds = planner.score(obs, seed=3, budget=60, method="paper")
    scored = refine(seeds, RefineConfig(n_seeds=N_SEEDS))
    return scene.robot, planner, obs, seeds, scored


def test_registered_by_name():
    assert {"paper_refined", "geometric_refined"} <= set(method_names())
    assert isinstance(get_method("paper_refined"), RefinedSampling)
    assert isinstance(get_method("geometric_refined"), RefinedGeometric)


def test_solves_are_data_and_refined_rows_are_valid_and_better(refined):
    robot, planner, obs, seeds, scored = refined
    report = scored.diagnostics["refinement"]
    assert len(report) == min(N_SEEDS, len(seeds)) and len(scored) == len(seeds)
    assert "refinement" not in seeds.diagnostics  # the input is not changed
    ctx = scored.context
    max_iter = RefineConfig().options.max_iter
    for e in report:
        assert {
            "status",
            "converged",
            "iterations",
            "time_s",
            "decision",
            "score_seed",
            "objective_seed",
            "objective",
            "constraint_violation",
            "contact_m",
            "opposition",
            "closure",
        } <= set(e)
        assert 0 <= e["iterations"] <= max_iter and e["time_s"] > 0
        assert e["converged"] == (e["status"] in CONVERGED_STATUSES)
        assert len(e["contact_m"]) == len(robot.metadata.fingertip_frames)
        assert all(0.0 <= f <= 1.0 for f in e["closure"])
        i = e["row"]
        if e["decision"] == "accepted":
            assert scored.score[i] == pytest.approx(e["score_refined"]) and e["score_refined"] > e["score_seed"]
            th = scored.theta[i]
            assert robot.limits.contains(th, tol=1e-6)
            assert not ctx.checker.check(th).in_collision and not ctx.checker.check_self(th).in_collision
            T = robot.hand_pose(th)
            F = compute_features(
                ctx.cloud.index,
                T[None, :3, 3],
                T[None, :3, :3],
                robot.closing_directions(th)[None],
                ctx.hand,
                robot.fingertip_positions(th)[None],
            )
            np.testing.assert_allclose(scored.features[i], F[0])  # the exact features, not the smooth ones
        else:  # the seed is kept, unchanged
            np.testing.assert_array_equal(scored.theta[i], seeds.theta[i])
            assert scored.score[i] == seeds.score[i]
    assert "refinement" in ctx.timings


def test_solves_converge_and_meet_the_contacts(refined):
    """On a training-class block (not a test-split scene), most solves end converged within the iteration
    budget, and a converged solve ends feasible: its hard constraints met, its smooth objective no worse than
    at the seed."""
    report = refined[4].diagnostics["refinement"]
    converged = [e for e in report if e["converged"]]
    assert len(converged) >= len(report) - 1
    for e in converged:
        assert e["constraint_violation"] <= 1.01e-2  # cm: 0.1 mm, the acceptable level
        assert e["objective"] <= e["objective_seed"] + 1e-6


def test_same_input_refines_the_same_way(refined):
    """Budgets are counts: the same rows give the same refined rows, iterations and decisions."""
    seeds, scored = refined[3], refined[4]
    again = refine(seeds, RefineConfig(n_seeds=N_SEEDS))
    np.testing.assert_array_equal(again.theta, scored.theta)
    first, second = scored.diagnostics["refinement"], again.diagnostics["refinement"]
    assert [e["iterations"] for e in first] == [e["iterations"] for e in second]
    assert [e["decision"] for e in first] == [e["decision"] for e in second]


def test_failed_solve_reports_its_status_and_keeps_the_seed(refined):
    robot, planner, obs, seeds, scored = refined
    problem = refinement_problem(robot)
    i = int(seeds.order()[0])
    ctx = seeds.context
    surface = ContactSurface.from_target(ctx.cloud.target_points, ctx.cloud.camera_position, ctx.cloud.support_z)
    setup = problem.prepare(robot, seeds.theta[i], ctx.cloud.index, surface, np.ones(problem.n_features), 0.0)
    problem._param(setup.params, "fine")[:] = np.nan  # an invalid number in the problem data
    out = problem.solve(robot, setup)
    assert not out.converged and out.status not in CONVERGED_STATUSES
    assert np.all(np.isfinite(out.theta))


def test_problem_is_built_once_per_robot_whatever_its_placement(refined):
    robot = refined[0]
    T = np.eye(4)
    T[:3, 3] = [0.2, -0.1, 0.0]
    assert refinement_problem(robot) is refinement_problem(robot.placed(T))


def test_any_method_can_end_with_refinement(refined):
    """``geometric_refined`` refines the rule's rows (ranked by the rule's priority); ``refine=False`` gives the
    rule's rows unchanged; ``paper_refined`` is the paper's samples refined."""
    robot, planner, obs, seeds, _ = refined
    plain = planner.score(obs, seed=3, method="geometric")
    same = planner.score(obs, seed=3, method=RefinedGeometric(refine=False))
    ref = planner.score(obs, seed=3, method=RefinedGeometric(n_seeds=2))
    assert ref.method == "geometric_refined" and len(ref) == len(plain)
    np.testing.assert_array_equal(same.theta, plain.theta)
    if plain.fallback is None and len(plain):
        report = ref.diagnostics["refinement"]
        assert [e["row"] for e in report] == [int(i) for i in plain.order()[:2]]
        np.testing.assert_array_equal(ref.priority, plain.priority)
    sampled = planner.score(obs, seed=3, budget=60, method=RefinedSampling(n_seeds=1))
    assert sampled.method == "paper_refined" and len(sampled.diagnostics["refinement"]) == 1
    with pytest.raises(ValueError, match="n_seeds"):
        RefinedSampling(n_seeds=-1)


def test_random_step_control_moves_the_same_rows_as_far_in_another_direction(refined):
    """The control (``step="random"``, ``geometric_random_step``) moves the rows refinement moves, by a step as long
    as the accepted one, in a direction of its own that passes the same exact re-check, drawn the same way for
    the same input; the rows refinement keeps, it keeps."""
    robot, planner, obs, seeds, scored = refined
    control = refine(seeds, RefineConfig(n_seeds=N_SEEDS, step="random"))
    again = refine(seeds, RefineConfig(n_seeds=N_SEEDS, step="random"))
    np.testing.assert_array_equal(control.theta, again.theta)
    ctx = control.context
    moved = 0
    for opt, rnd in zip(scored.diagnostics["refinement"], control.diagnostics["refinement"], strict=True):
        assert opt["step"] == "optimised" and rnd["step"] == "random" and opt["row"] == rnd["row"]
        assert rnd["iterations"] == opt["iterations"]  # the same solve; only the step applied differs
        i = rnd["row"]
        if rnd["decision"] == "accepted":
            moved += 1
            assert opt["decision"] == "accepted"
            assert rnd["step_norm"] == pytest.approx(opt["step_norm"], rel=1e-9)
            th = control.theta[i]
            assert np.linalg.norm(th - seeds.theta[i]) == pytest.approx(rnd["step_norm"], rel=1e-9)
            assert robot.limits.contains(th, tol=1e-6) and not ctx.checker.check(th).in_collision
            assert not np.allclose(th, scored.theta[i])
        else:
            assert rnd["step_norm"] == 0.0
            np.testing.assert_array_equal(control.theta[i], seeds.theta[i])
    assert moved >= 1
    assert isinstance(get_method("geometric_random_step"), RandomStepGeometric)
    assert get_method("geometric_random_step").config.step == "random"
    with pytest.raises(ValueError, match="step"):
        RefineConfig(step="sideways").validate()
    with pytest.raises(ValueError, match="random_draws"):
        RefineConfig(random_draws=0).validate()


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


def test_a_rows_backoff_bound_holds_its_hand_on_the_approach(refined):
    """With every row's back-off bounded at 0 (``ScoredGrasps.max_backoff_m``), no accepted step moves a hand centre
    back along its seed's approach; a step the unbounded refinement took that backed off is not taken whole."""
    robot, planner, obs, seeds, scored = refined
    bounded = refine(dataclasses.replace(seeds, max_backoff_m=np.zeros(len(seeds))), RefineConfig(n_seeds=N_SEEDS))
    free = {e["row"]: e for e in scored.diagnostics["refinement"]}
    for e in bounded.diagnostics["refinement"]:
        i = e["row"]
        a, c0 = seeds.transform_hand_to_world[i][:3, 0], seeds.transform_hand_to_world[i][:3, 3]
        back = float(-(bounded.transform_hand_to_world[i][:3, 3] - c0) @ a)
        assert back <= 1e-6
        free_back = float(-(scored.transform_hand_to_world[i][:3, 3] - c0) @ a)
        if free[i]["decision"] == "accepted" and free_back > 1e-4:
            assert "hand backed off its approach beyond the row's bound" in e["step_reasons"]
            assert not np.allclose(bounded.theta[i], scored.theta[i])


def test_rows_the_method_keeps_are_not_refined(refined):
    """``ScoredGrasps.refinable``: a row the method keeps gets no solve and comes back as it was."""
    robot, planner, obs, seeds, scored = refined
    keep = np.zeros(len(seeds), dtype=bool)
    first = int(seeds.order()[0])
    keep[first] = True  # only the best row may move
    out = refine(dataclasses.replace(seeds, refinable=keep), RefineConfig(n_seeds=N_SEEDS))
    assert [e["row"] for e in out.diagnostics["refinement"]] == [first]
    others = np.arange(len(seeds)) != first
    np.testing.assert_array_equal(out.theta[others], seeds.theta[others])
    np.testing.assert_array_equal(out.theta[first], scored.theta[first])  # as the unmasked refinement moved it


def test_a_per_row_field_of_the_wrong_length_is_refused_by_name(refined):
    seeds = refined[3]
    from grasp_opt.errors import PlannerInputError

    for field, value in (("max_backoff_m", np.zeros(len(seeds) + 1)), ("refinable", np.ones(1, dtype=bool))):
        with pytest.raises(PlannerInputError, match=field):
            refine(dataclasses.replace(seeds, **{field: value}), RefineConfig(n_seeds=1))


def test_a_fixed_hand_keeps_its_preshape_and_the_arm_still_moves(refined):
    """``RefineOptions(hand="fixed")``: every solve ends with the hand's dofs at the seed's; the arm's may move, and the
    random control moves the arm's only too."""
    from grasp_opt.refine import RefineOptions

    robot, planner, obs, seeds, scored = refined
    n = robot.n_arm
    options = RefineOptions(hand="fixed")
    fixed = refine(seeds, RefineConfig(n_seeds=N_SEEDS, options=options))
    control = refine(seeds, RefineConfig(n_seeds=N_SEEDS, options=options, step="random"))
    moved = 0
    for out in (fixed, control):
        for e in out.diagnostics["refinement"]:
            i = e["row"]
            np.testing.assert_array_equal(out.theta[i][n:], seeds.theta[i][n:])
            moved += e["decision"] == "accepted" and not np.allclose(out.theta[i][:n], seeds.theta[i][:n])
    assert moved > 0
    with pytest.raises(ValueError, match="RefineOptions.hand"):
        RefineOptions(hand="loose").validate()
