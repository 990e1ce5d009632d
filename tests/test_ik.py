"""Inverse kinematics: reachable targets are reached, unreachable ones fail as data, limits hold."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import InputError, solve_ik


def test_reaches_reachable_targets_within_limits(robot):
    rng = np.random.default_rng(1)
    hits = 0
    for k in range(20):
        theta = robot.random_theta(rng)
        theta[robot.n_arm :] = 0.0
        res = solve_ik(robot, robot.hand_pose(theta), seed=k, max_restarts=15)
        assert robot.limits.contains(res.theta)
        if res.success:
            hits += 1
            np.testing.assert_allclose(robot.hand_pose(res.theta), robot.hand_pose(theta), atol=1e-3)
            assert res.position_error < 1e-4 and res.rotation_error < 1e-3
    assert hits >= 18


def test_unreachable_target_fails_as_data(robot):
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 0.0]
    res = solve_ik(robot, T, max_restarts=2)
    assert not res.success and res.position_error > 1.0
    assert res.iterations > 0


def test_hand_values_are_kept_and_base_is_honoured(wam):
    rng = np.random.default_rng(2)
    theta = wam.random_theta(rng)
    theta[7:] = [0.5, 0.2, 0.3, 0.4]
    T_base = np.eye(4)
    T_base[:3, 3] = [-0.6, 0.1, -0.2]
    try:
        wam.set_base(T_base)
        target = wam.hand_pose(theta)
        res = solve_ik(wam, target, hand=theta[7:], max_restarts=15)
        assert res.success
        np.testing.assert_allclose(res.theta[7:], theta[7:])
        np.testing.assert_allclose(wam.hand_pose(res.theta), target, atol=1e-3)
    finally:
        wam.set_base(np.eye(4))


def test_bad_targets_raise(robot):
    T = np.eye(4)
    T[0, 3] = np.nan
    with pytest.raises(InputError, match="transform_target_to_world"):
        solve_ik(robot, T)
    with pytest.raises(InputError, match="transform_target_to_world"):
        solve_ik(robot, np.eye(3))
    with pytest.raises(InputError, match="hand"):
        solve_ik(robot, np.eye(4), hand=np.zeros(7))
