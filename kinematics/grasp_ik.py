"""Inverse kinematics for a grasp: the hand pose as given or, for a hand that grasps the same turned half a turn
about its approach axis (``hand.json``'s ``half_turn_symmetric``), that twin.

A parallel gripper's two poses that differ by half a turn about the approach are one grasp, but not one arm
configuration: a wrist roll whose joint limits leave a gap (the Katana 6M180's covers 336 of 360 degrees) reaches
one and not the other. The pose as given is tried first, so a reachable grasp keeps the orientation it was given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics._checks import as_transform
from kinematics.errors import InputError
from kinematics.ik import solve_ik
from kinematics.robot import Robot

__all__ = ["GraspIK", "grasp_poses", "solve_grasp_ik"]

#: Random restarts of the twin's IK, after its start from the configuration the first IK ended at.
TWIN_RESTARTS = 2


@dataclass(frozen=True)
class GraspIK:
    """A grasp reached by :func:`solve_grasp_ik`: ``theta`` (arm joints and the given hand values),
    ``transform_hand_to_world`` the pose it reaches the tolerances of (the grasp's own or its twin), ``twin`` whether
    it is the twin, and the hand's ``position_error`` (m) and ``rotation_error`` (rad) from that pose."""

    theta: np.ndarray
    transform_hand_to_world: np.ndarray
    twin: bool
    position_error: float
    rotation_error: float


def grasp_poses(robot: Robot, transform_hand_to_world) -> tuple[np.ndarray, ...]:
    """The hand poses (4x4, world) that make the grasp ``transform_hand_to_world``: the pose itself and, for a
    ``half_turn_symmetric`` hand, the pose turned half a turn about its approach axis."""
    T = as_transform(transform_hand_to_world, "transform_hand_to_world")
    if robot.metadata.half_turn_symmetric:
        return (T, robot.metadata.transform_half_turn(T))
    return (T,)


def solve_grasp_ik(
    robot: Robot,
    transform_hand_to_world,
    hand,
    seed: int,
    position_tolerance: float,
    rotation_tolerance: float,
    twins: bool = True,
) -> GraspIK | None:
    """IK (:func:`kinematics.solve_ik` from ``seed``, hand dofs ``hand``) for each of the grasp's poses in turn
    (:func:`grasp_poses`; only the pose as given where ``twins`` is off); the first whose hand lands within
    ``position_tolerance`` (m) of it and ``rotation_tolerance`` (rad) of its rotation, or None where none does. The
    twin's IK starts from the configuration the first ended at (where a wrist roll's limit stopped it, the arm is
    already in place) with ``TWIN_RESTARTS`` random restarts, not the full count: most grasps IK does not reach are
    out of the arm's reach, and their twins are too."""
    T0 = as_transform(transform_hand_to_world, "transform_hand_to_world")
    for name, v in (("position_tolerance", position_tolerance), ("rotation_tolerance", rotation_tolerance)):
        if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v) or v <= 0:
            raise InputError(f"{name} must be a positive number (m or rad); got {v!r}")
    poses = grasp_poses(robot, T0) if twins else (T0,)
    first = None
    for k, T in enumerate(poses):
        if first is None:
            ik = first = solve_ik(robot, T, hand=hand, seed=seed)
        else:  # the twin from the arm the first reached: the same place, the hand turned
            ik = solve_ik(robot, T, hand=hand, theta_init=first.theta, seed=seed, max_restarts=TWIN_RESTARTS)
        T_hand = robot.hand_pose(ik.theta)
        dR = T_hand[:3, :3].T @ T[:3, :3]
        angle = float(np.arccos(np.clip((np.trace(dR) - 1.0) / 2.0, -1.0, 1.0)))
        dist = float(np.linalg.norm(T_hand[:3, 3] - T[:3, 3]))
        if dist <= position_tolerance and angle <= rotation_tolerance:
            return GraspIK(ik.theta, T, k > 0, dist, angle)
    return None
