"""The approach-planner family: the straight segment, OMPL RRTConnect around a wall, determinism, timeouts as a
status, the table box, and the planner's diagnostics on a recorded clutter scene; a detour executed in the harness."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_opt import GraspPlanner, PlannerConfig, PlannerInputError
from grasp_opt.approach import (
    ApproachProblem,
    JointSpaceValidity,
    approach_planner_names,
    get_approach_planner,
    path_length,
    support_obstacle,
)
from grasp_opt.approach.family import segment_states
from kinematics import CollisionChecker


@pytest.fixture(scope="module")
def wall(wam):
    """The WAM swinging joint 1 from home by 2.5 rad, a 10 cm cube where the hand passes half way."""
    n = wam.n_arm
    start = wam.theta_home.copy()
    goal = start.copy()
    goal[0] = 2.5
    mid = start.copy()
    mid[0] = 1.25
    checker = CollisionChecker(wam, include_fingers=True)
    T = np.eye(4)
    T[:3, 3] = wam.hand_pose(mid)[:3, 3]
    checker.add_box("wall", [0.05, 0.05, 0.05], T)
    validity = JointSpaceValidity(checker, start[n:])
    lo, hi = wam.limits.lower[:n], wam.limits.upper[:n]
    return lambda seed=3, limit=20_000, v=validity: ApproachProblem(start[:n], goal[:n], lo, hi, v, 0.05, limit, seed)


def test_registry_lists_the_planners_and_names_them_in_errors():
    assert approach_planner_names() == ("straight", "rrt_connect")
    with pytest.raises(PlannerInputError, match="straight, rrt_connect"):
        get_approach_planner("prm")


def test_unknown_planner_in_the_config_fails_when_the_planner_is_made(wam):
    with pytest.raises(PlannerInputError, match="known approach planners"):
        GraspPlanner(wam, config=PlannerConfig(approach_planner="rrt"))


def test_straight_is_blocked_by_the_wall_and_rrt_connect_goes_around(wall):
    straight = get_approach_planner("straight").solve(wall())
    assert straight.path is None
    assert straight.diagnostics.status == "no_path" and straight.diagnostics.straight_blocked is True
    out = get_approach_planner("rrt_connect").solve(wall())
    d = out.diagnostics
    assert out.ok and d.used == "rrt_connect" and d.straight_blocked is True
    problem = wall()
    np.testing.assert_array_equal(out.path[0], problem.start)
    np.testing.assert_array_equal(out.path[-1], problem.goal)
    assert d.n_waypoints == len(out.path) >= 3
    assert d.path_length_rad == pytest.approx(path_length(out.path))
    assert d.path_length_rad > np.linalg.norm(problem.goal - problem.start)  # a detour
    assert 0 < d.n_state_checks <= problem.max_checks + 50  # the budget (RRTConnect checks a motion at a time)
    # every state of the path, at a finer step than the planner's, is clear of the wall and of itself
    v = problem.validity
    for q0, q1 in zip(out.path[:-1], out.path[1:], strict=True):
        assert v(q0)
        assert all(v(q) for q in segment_states(q0, q1, 0.02))
    assert np.all(out.path >= problem.lower) and np.all(out.path <= problem.upper)


def test_rrt_connect_is_deterministic_with_its_seed(wall):
    planner = get_approach_planner("rrt_connect")
    a, b = planner.solve(wall(seed=7)), planner.solve(wall(seed=7))
    np.testing.assert_array_equal(a.path, b.path)
    others = [planner.solve(wall(seed=s)).path for s in (8, 9, 10)]
    assert any(p.shape != a.path.shape or not np.array_equal(p, a.path) for p in others)  # the seed matters


def test_a_free_straight_segment_is_used_as_is(wam):
    n = wam.n_arm
    checker = CollisionChecker(wam, include_fingers=True)
    far = np.eye(4)
    far[:3, 3] = 5.0
    checker.add_sphere("far", 0.05, far)
    goal = wam.theta_home[:n] + 0.3
    problem = ApproachProblem(
        wam.theta_home[:n],
        goal,
        wam.limits.lower[:n],
        wam.limits.upper[:n],
        JointSpaceValidity(checker, wam.theta_home[n:]),
        0.05,
        20_000,
        0,
    )
    out = get_approach_planner("rrt_connect").solve(problem)
    assert out.ok and out.diagnostics.used == "straight" and out.diagnostics.straight_blocked is False
    assert out.path.shape == (2, n)
    assert out.diagnostics.n_state_checks == 2 + len(segment_states(problem.start, goal, 0.05))


class _JointBand(JointSpaceValidity):
    """Valid unless joint 1 is inside (0.5, 2.0) rad: no path from 0 to 2.5 exists."""

    def __call__(self, q_arm) -> bool:
        self.n_checks += 1
        return not (0.5 < q_arm[0] < 2.0)


def test_a_spent_budget_is_the_status_no_path_not_an_exception(wam, wall):
    band = _JointBand(CollisionChecker(wam), wam.theta_home[wam.n_arm :])
    out = get_approach_planner("rrt_connect").solve(wall(limit=3000, v=band))
    assert out.path is None and not out.ok
    assert out.diagnostics.status == "no_path" and out.diagnostics.straight_blocked is True
    assert "RRTConnect" in out.diagnostics.detail and "budget 3000 checks" in out.diagnostics.detail
    assert 3000 <= out.diagnostics.n_state_checks < 3000 + 500  # the budget, and at most one extension beyond


def test_the_safety_time_limit_is_a_reported_status(wam, wall):
    band = _JointBand(CollisionChecker(wam), wam.theta_home[wam.n_arm :])
    problem = dataclasses.replace(wall(limit=10**9, v=band), safety_time_s=0.05)
    out = get_approach_planner("rrt_connect").solve(problem)
    assert out.path is None and out.diagnostics.status == "safety_time_limit"
    assert "safety limit" in out.diagnostics.detail


def test_the_budget_is_a_count_of_checks(wall):
    with pytest.raises(PlannerInputError, match="max_checks"):
        dataclasses.replace(wall(), max_checks=0.5)


def test_a_goal_in_collision_is_reported_without_planning(wam, wall):
    problem = wall()
    v = problem.validity
    bad = ApproachProblem(problem.start, problem.start.copy(), problem.lower, problem.upper, v, 0.05, 20_000, 0)
    # the goal inside the wall: the start swung half way
    goal = problem.start.copy()
    goal[0] = 1.25
    checker = CollisionChecker(wam, include_fingers=True)
    T = np.eye(4)
    theta = wam.theta_home.copy()
    theta[0] = 1.25
    T[:3, :3] = wam.hand_pose(theta)[:3, :3]
    T[:3, 3] = wam.geometry_poses(theta)[wam.geometry_names.index("bh_palm_body")][:3, 3]
    checker.add_sphere("in_palm", 0.03, T)
    inside = ApproachProblem(
        problem.start,
        goal,
        problem.lower,
        problem.upper,
        JointSpaceValidity(checker, wam.theta_home[wam.n_arm :]),
        0.05,
        20_000,
        0,
    )
    out = get_approach_planner("rrt_connect").solve(inside)
    assert out.diagnostics.status == "invalid_goal" and "bh_palm_body" in out.diagnostics.detail
    assert out.diagnostics.time_s < 0.05
    assert get_approach_planner("straight").solve(bad).ok  # start == goal: a zero-length path


def test_the_table_box_lies_under_the_perceived_support(wam):
    from grasp_opt.perception.cloud import PreparedCloud, support_height
    from grasp_opt.perception.observation import Observation

    rng = np.random.default_rng(0)
    table = np.column_stack([rng.uniform(0.2, 0.8, 4000), rng.uniform(-0.3, 0.3, 4000), rng.normal(0.1, 0.002, 4000)])
    obj = np.column_stack([rng.uniform(0.45, 0.55, 800), rng.uniform(-0.05, 0.05, 800), rng.uniform(0.1, 0.2, 800)])
    pts = np.vstack([table, obj])
    cloud = PreparedCloud(Observation.from_points(pts), pts, support_height(pts), None)
    box = support_obstacle(cloud)
    top = box.transform_box_to_world[2, 3] + box.half_extents[2]
    assert top == pytest.approx(cloud.support_z - 0.03, abs=1e-9)
    np.testing.assert_allclose(box.transform_box_to_world[:2, 3], [0.5, 0.0], atol=0.01)
    np.testing.assert_allclose(box.half_extents[:2], [0.3, 0.3], atol=0.01)
    flat = np.column_stack([rng.uniform(0, 1, 500), rng.uniform(0, 1, 500), rng.uniform(0, 1, 500)])
    assert support_obstacle(PreparedCloud(Observation.from_points(flat), flat, None, None)) is None


@pytest.fixture
def clutter_plan(recorded_plan):
    """The WAM's plan on a recorded kitchen clutter (tests/data/recorded)."""
    return recorded_plan("wam_clutter_kitchen_2", "paper", 5)


def test_the_planner_reports_its_approach(clutter_plan):
    robot, obs, planner, res = clutter_plan
    assert res.ok, res.reason
    a = res.approach
    assert a is not None and a.planner == "rrt_connect" and a.status == "ok" and a.time_s > 0
    assert a.used in ("straight", "rrt_connect") and np.isfinite(a.path_length_rad)
    assert res.approach_attempts[-1] == a
    assert res.plan.approach == a and res.plan.as_dict()["approach"]["status"] == "ok"
    np.testing.assert_array_equal(res.path[0], robot.theta_home[: robot.n_arm])
    np.testing.assert_allclose(res.path[-1], res.theta_pregrasp[: robot.n_arm])


def test_the_path_checker_holds_the_table_box(clutter_plan):
    robot, obs, planner, res = clutter_plan
    scored = planner.score(obs, seed=5)
    assert "table_below" in scored.context.path_checker.obstacle_names
    assert "table_below" not in scored.context.checker.obstacle_names  # the grasp checks are unchanged
    off = GraspPlanner(robot, config=PlannerConfig(table_obstacle=False)).score(obs, seed=5)
    assert "table_below" not in off.context.path_checker.obstacle_names


class _ForbidMidpoint(JointSpaceValidity):
    """The real checks, plus a joint-space ball around the straight segment's midpoint: forces a detour."""

    def __init__(self, checker, hand, mid, radius):
        super().__init__(checker, hand)
        self.mid, self.radius = mid, radius

    def __call__(self, q_arm) -> bool:
        if np.linalg.norm(np.asarray(q_arm) - self.mid) < self.radius:
            self.n_checks += 1
            return False
        return super().__call__(q_arm)


def test_an_rrt_connect_detour_executes_in_the_harness_without_collision(wam):
    """The harness's arm follows a multi-waypoint OMPL path around the clutter: the path's clearance (octree,
    table box, margins, self) is enough for the simulated arm."""
    from grasp_opt import GraspPlan
    from sim.episode import Episode

    ep = Episode.start(wam, "clutter_kitchen", seed=404)
    res = ep.plan(seed=404, method="paper")
    assert res.ok, res.reason
    plan, n = res.plan, wam.n_arm
    start, goal = plan.path[0], plan.path[-1]
    scored = ep.score(seed=404, method="paper")
    v = _ForbidMidpoint(
        scored.context.path_checker, plan.theta[n:], (start + goal) / 2, 0.25 * np.linalg.norm(goal - start)
    )
    out = get_approach_planner("rrt_connect").solve(
        ApproachProblem(start, goal, wam.limits.lower[:n], wam.limits.upper[:n], v, 0.05, 20_000, 404)
    )
    assert out.ok and out.diagnostics.used == "rrt_connect" and len(out.path) >= 3
    detour = GraspPlan(plan.theta, plan.theta_pregrasp, out.path, plan.transform_hand_to_world, out.diagnostics)
    outcome = ep.execute(detour, mode="arm")
    assert outcome.failure_reason not in ("approach_collision", "unreachable", "sim_unstable"), outcome.detail
