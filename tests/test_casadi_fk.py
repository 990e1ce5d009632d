"""The CasADi transcription equals Pinocchio (values, Jacobians) and its Jacobians equal finite differences."""

from __future__ import annotations

import numpy as np

from kinematics.casadi_fk import casadi_kinematics


def test_values_and_jacobians_equal_pinocchio(robot):
    ck = casadi_kinematics(robot)
    rng = np.random.default_rng(7)
    frame = robot.metadata.hand_frame
    Jp_f, Jw_f = ck.position_jacobian(frame), ck.angular_jacobian(frame)
    for theta in robot.random_theta(rng, 25):
        p, R = ck.hand(theta)
        T = robot.hand_pose(theta)
        np.testing.assert_allclose(np.array(p).ravel(), T[:3, 3], atol=1e-10)
        np.testing.assert_allclose(np.array(R), T[:3, :3], atol=1e-10)
        np.testing.assert_allclose(np.array(ck.fingertips(theta)).T, robot.fingertip_positions(theta), atol=1e-10)
        P, Rg = ck.geometries(theta)
        poses = robot.geometry_poses(theta)
        np.testing.assert_allclose(np.array(P).T, poses[:, :3, 3], atol=1e-10)
        np.testing.assert_allclose(np.array(Rg).T.reshape(-1, 3, 3).transpose(0, 2, 1), poses[:, :3, :3], atol=1e-10)
        J = robot.frame_jacobian(theta, frame)
        np.testing.assert_allclose(np.array(Jp_f(theta)), J[:3], atol=1e-10)
        np.testing.assert_allclose(np.array(Jw_f(theta)), J[3:], atol=1e-10)


def test_jacobian_matches_finite_differences(robot):
    ck = casadi_kinematics(robot)
    frame = robot.metadata.hand_frame
    f, Jf = ck.frame(frame), ck.position_jacobian(frame)
    rng = np.random.default_rng(8)
    h = 1e-6
    for theta in robot.random_theta(rng, 5):
        J = np.array(Jf(theta))
        for k in range(robot.dof):
            d = np.zeros(robot.dof)
            d[k] = h
            fd = (np.array(f(theta + d)[0]) - np.array(f(theta - d)[0])).ravel() / (2 * h)
            np.testing.assert_allclose(fd, J[:, k], atol=1e-7)


def test_base_transform_is_included(wam):
    T = np.eye(4)
    T[:3, 3] = [0.3, -0.2, 0.1]
    wam.set_base(T)
    try:
        ck = casadi_kinematics(wam)
        theta = wam.theta_home
        np.testing.assert_allclose(np.array(ck.hand(theta)[0]).ravel(), wam.hand_pose(theta)[:3, 3], atol=1e-12)
    finally:
        wam.set_base(np.eye(4))
