"""Inverse kinematics: a hand (or any frame) pose target -> theta, with joint limits and restarts.

Damped least squares on Pinocchio's frame Jacobian (the classic ``oMdes`` loop of Pinocchio's examples), the
arm joints only: the hand dofs are given and kept. Each step is clamped to the joint limits. When a start
does not converge, the solver restarts from random seeds drawn from ``seed``. Failure is a result, not an
exception.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from kinematics._checks import as_finite_array, as_transform
from kinematics.robot import Robot

__all__ = ["PREGRASP_TOLERANCE", "IKResult", "IKTolerance", "solve_ik"]


@dataclass(frozen=True)
class IKTolerance:
    """When an IK solution counts as reached: ``position`` (m) and ``rotation`` (rad) errors of the frame."""

    position: float
    rotation: float

    def kwargs(self) -> dict[str, float]:
        """As :func:`solve_ik`'s ``position_tolerance`` and ``rotation_tolerance`` arguments."""
        return {"position_tolerance": self.position, "rotation_tolerance": self.rotation}


#: The pre-grasp's and every via pose's tolerance: 1 mm and 10 mrad. The grasp pose itself is solved to
#: :func:`solve_ik`'s defaults (0.1 mm, 1 mrad).
PREGRASP_TOLERANCE = IKTolerance(position=1e-3, rotation=1e-2)


@dataclass(frozen=True)
class IKResult:
    """Outcome of :func:`solve_ik`.

    ``position_error`` in metres and ``rotation_error`` in radians are those of the returned ``theta``
    (the best start when none converged); ``iterations`` counts steps over all starts.
    """

    success: bool
    theta: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int
    restarts: int


def solve_ik(
    robot: Robot,
    transform_target_to_world,
    hand=None,
    frame: str | None = None,
    theta_init=None,
    seed: int = 0,
    max_restarts: int = 12,
    max_iterations: int = 60,
    position_tolerance: float = 1e-4,
    rotation_tolerance: float = 1e-3,
    rotation_weight: float = 1.0,
    damping: float = 1e-6,
    max_step: float = 0.5,
) -> IKResult:
    """Find arm joints so that ``frame`` (default: the hand frame) reaches ``transform_target_to_world``.

    Args:
        robot: the robot (its base transform is honoured).
        transform_target_to_world: 4x4 target pose of ``frame`` in the world.
        hand: hand dof values (len = number of hand dofs); default: their ``open`` values.
        frame: frame to place; default the hand frame.
        theta_init: first start (default: the robot's home); later starts are random within limits.
        seed: seeds the random restarts.
        max_step: largest change of any joint in one iteration, in radians (or metres).
        rotation_weight: weight of the rotation error (m per rad) against the position error; a 5-dof arm
            cannot reach every orientation, so lower it there and judge ``rotation_error`` yourself.
    """
    T_target = as_transform(transform_target_to_world, "transform_target_to_world")
    meta = robot.metadata
    n_hand = len(meta.hand_dofs)
    if hand is None:
        hand = np.array([d.open for d in meta.hand_dofs])
    hand = as_finite_array(hand, "hand", (n_hand,))
    frame = frame or meta.hand_frame
    fid = robot.frame_id(frame)
    start = robot.theta_home.copy() if theta_init is None else robot.check_theta(theta_init, "theta_init").copy()
    start[robot.n_arm :] = hand
    # Target in the model's base frame.
    oMdes = pin.SE3(np.linalg.inv(robot.transform_base_to_world) @ T_target)
    lo, hi = robot.limits.lower[: robot.n_arm], robot.limits.upper[: robot.n_arm]
    E = robot.expansion[:, : robot.n_arm]
    q_hand = robot.expansion[:, robot.n_arm :] @ hand + robot.expansion_offset  # hand joints and coupling offsets
    W = np.diag([1.0, 1.0, 1.0, rotation_weight, rotation_weight, rotation_weight])
    W_soft = np.diag([1.0, 1.0, 1.0, 0.1 * rotation_weight, 0.1 * rotation_weight, 0.1 * rotation_weight])
    rng = np.random.default_rng(seed)
    model, data = robot.model, robot.data
    best = None
    total_iters = 0
    for restart in range(max_restarts + 1):
        arm = start[: robot.n_arm] if restart == 0 else rng.uniform(lo, hi)
        for it in range(max_iterations):
            total_iters += 1
            # Position first: the first third of a start weighs rotation by 0.1 (a wider basin of attraction).
            Wk = W if it >= max_iterations // 3 else W_soft
            q = E @ arm + q_hand
            pin.computeJointJacobians(model, data, q)  # also runs forward kinematics
            iMd = pin.updateFramePlacement(model, data, fid).actInv(oMdes)
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL) @ E
            err = pin.log6(iMd).vector
            pos_err, rot_err = np.linalg.norm(err[:3]), np.linalg.norm(err[3:])
            if pos_err < position_tolerance and (rotation_weight == 0 or rot_err < rotation_tolerance):
                break
            if it == max_iterations // 3 and pos_err > 0.05:
                break  # not even near the position: restart instead of polishing
            Jl = pin.Jlog6(iMd.inverse()) @ J
            Jw, ew = Wk @ Jl, Wk @ err
            step = Jw.T @ np.linalg.solve(Jw @ Jw.T + damping * np.eye(6), ew)
            norm = np.abs(step).max()
            if norm > max_step:  # trust region: long Gauss-Newton steps from far starts overshoot
                step *= max_step / norm
            arm = np.clip(arm + step, lo, hi)
        q = E @ arm + q_hand
        pin.framesForwardKinematics(model, data, q)
        err = pin.log6(data.oMf[fid].actInv(oMdes)).vector
        pos_err, rot_err = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
        ok = pos_err < position_tolerance and (rotation_weight == 0 or rot_err < rotation_tolerance)
        score = pos_err + rotation_weight * rot_err
        if best is None or score < best[0]:
            best = (score, arm.copy(), pos_err, rot_err)
        if ok:
            return IKResult(True, np.concatenate([arm, hand]), pos_err, rot_err, total_iters, restart)
    _, arm, pos_err, rot_err = best
    return IKResult(False, np.concatenate([arm, hand]), pos_err, rot_err, total_iters, max_restarts)
