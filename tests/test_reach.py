"""The reach check (kinematics.reach) and the planner's messages that use it."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import InputError, reach_check, reach_map


def _placed(robot, xyz):
    T = np.eye(4)
    T[:3, 3] = xyz
    return robot.placed(T)


def test_the_reach_map_is_cached_and_in_the_base_frame(robot):
    m = reach_map(robot)
    assert reach_map(robot) is m
    assert m.samples_base.shape == (4000, 3) and 0 < m.spacing_m < 0.1
    assert m.radius_m == pytest.approx(np.linalg.norm(m.samples_base, axis=1).max())
    assert reach_map(_placed(robot, (1.0, 2.0, 3.0))) is m  # one map for every placement


def test_a_forward_kinematics_point_is_reachable_with_its_approach(robot):
    r = _placed(robot, (-0.4, 0.1, 0.0))
    rng = np.random.default_rng(3)
    for theta in r.random_theta(rng, 4):
        T = r.hand_pose(theta)
        res = reach_check(r, T[:3, 3])
        assert res.reachable and res.beyond_reach_m == 0 and res.distance_to_workspace_m == 0, res.message
        assert "is reachable" in res.message
        with_approach = reach_check(r, T[:3, 3], T[:3, 0])
        assert with_approach.position_reachable
        if r.metadata.orients_freely:  # such an arm reaches any orientation it has shown; a 5-dof one need not
            assert with_approach.reachable, with_approach.message


def test_a_far_point_is_beyond_reach_by_the_stated_distance(robot):
    base = np.array([-0.5, 0.0, 0.1])
    r = _placed(robot, base)
    m = reach_map(r)
    direction = np.array([1.0, 0.0, 0.0])
    point = base + (m.radius_towards(direction) + 0.3) * direction
    res = reach_check(r, point)
    assert not res.reachable and not res.position_reachable
    assert res.beyond_reach_m == pytest.approx(0.3, abs=1e-9)
    assert res.distance_to_workspace_m > 0.2
    assert "0.30 m beyond the arm's reach from its base at (-0.500, 0.000, 0.100)" in res.message
    assert "move the robot or the object" in res.message


def test_an_impossible_approach_is_named(katana):
    r = _placed(katana, (-0.36, 0.0, 0.0))
    point = (-0.1, 0.0, 0.02)  # on the table in front of the Katana
    assert reach_check(r, point, (0.0, 0.0, -1.0)).reachable  # top-down works
    res = reach_check(r, point, (0.0, 0.0, 1.0))  # from below the table: a 5-dof arm cannot
    assert res.position_reachable and not res.reachable
    assert "not with the hand approaching along (0.00, 0.00, 1.00)" in res.message


@pytest.mark.parametrize(
    ("point", "approach", "match"),
    [
        ((0, 0), None, "point_world must have shape"),
        ((0, 0, np.nan), None, "NaN"),
        ((0, 0, 0), (0, 0, 0), "non-zero direction"),
    ],
)
def test_bad_input_is_refused(katana, point, approach, match):
    with pytest.raises(InputError, match=match):
        reach_check(katana, point, approach)


def test_the_planner_says_how_far_the_target_is_beyond_reach(recorded):
    import warnings

    from grasp_opt import GraspPlanner

    robot, obs, _ = recorded("katana_single_block_2")  # a block in front of the Katana
    T = robot.transform_base_to_world.copy()
    T[0, 3] -= 0.8  # the robot stepped 0.8 m back from the table
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        planner = GraspPlanner(robot.placed(T))
    res = planner.plan(obs, seed=0, budget=200)
    assert res.status == "no_grasp"
    assert "unreachable (IK)" in res.reason and "beyond the arm's reach from its base at (" in res.reason, res.reason
    assert "move the robot or the object" in res.reason
