"""Scripted grasps from ground truth, for tests and benchmarks of the harness (never for the planner), and
the planning that turns a raw theta into a :class:`grasp_opt.GraspPlan` the harness can execute."""

from __future__ import annotations

import numpy as np

from grasp_opt import GraspPlan
from kinematics import PREGRASP_TOLERANCE, Robot, solve_ik
from sim.errors import SimError
from sim.scene import Scene

__all__ = ["plan_from_theta", "top_down_grasp", "top_down_plan"]


def top_down_grasp(scene: Scene, above: float, dx: float = 0.0, index: int = 0) -> np.ndarray:
    """theta of a top-down grasp of object ``index`` closing across its middle (local y) dimension, the hand
    centre ``above`` metres over the object's centre (shifted ``dx`` along world x)."""
    T_o = scene.objects[index].transform_object_to_world
    a = np.array([0.0, 0.0, -1.0])
    c = T_o[:3, 1].copy()
    c[2] = 0.0
    c /= np.linalg.norm(c)
    T = np.eye(4)
    T[:3, :3] = np.c_[a, c, np.cross(a, c)]
    T[:3, 3] = T_o[:3, 3] + [dx, 0.0, above]
    res = solve_ik(scene.robot, T, seed=0)
    if not res.success:
        raise SimError(
            f"no IK for the scripted grasp ({res.position_error:.3f} m, {np.degrees(res.rotation_error):.1f} deg off)"
        )
    return res.theta


def plan_from_theta(robot: Robot, theta, seed: int = 0) -> GraspPlan:
    """A :class:`GraspPlan` for a scripted grasp ``theta``: the pre-grasp (the hand backed off by the robot's
    ``pregrasp_standoff`` along its approach axis, same fingers) solved by IK from ``theta``, and the path a
    straight joint segment from the robot's home to it. Nothing is collision-checked: this is the plan a
    scripted grasp stands for, not the planner's. Raises :class:`SimError` when the pre-grasp has no IK."""
    theta = robot.check_theta(theta, "theta")
    n_arm = robot.n_arm
    T = robot.hand_pose(theta)
    T_pre = robot.metadata.transform_pregrasp_to_world(T)
    ik = solve_ik(robot, T_pre, hand=theta[n_arm:], theta_init=theta, seed=seed, **PREGRASP_TOLERANCE.kwargs())
    if not ik.success:
        raise SimError(
            f"no IK for the pre-grasp of this theta ({ik.position_error * 100:.1f} cm, "
            f"{np.degrees(ik.rotation_error):.1f} deg off): the hand cannot back off "
            f"{robot.metadata.pregrasp_standoff} m along its approach axis from this grasp"
        )
    pre = ik.theta
    path = np.stack([robot.theta_home[:n_arm], pre[:n_arm]])
    return GraspPlan(theta, pre, path, T)


def top_down_plan(scene: Scene, above: float, dx: float = 0.0, index: int = 0) -> GraspPlan:
    """:func:`top_down_grasp` as a plan (:func:`plan_from_theta`)."""
    return plan_from_theta(scene.robot, top_down_grasp(scene, above, dx, index))
