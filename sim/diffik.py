"""Differential inverse kinematics of the arm with mink: the hand frame along a straight Cartesian line.

:class:`ArmDiffIK` wraps a mink ``Configuration`` on a kinematic model of the robot *arm alone*: the
robot's own model file, placed at the scene's base pose, with the hand's joints (everything under the
metadata's ``hand_root_body``) removed. The hand frame sits on the hand root, so it does not depend on
the fingers; removing their joints (instead of freezing them with a ``DofFreezingTask``) leaves mink a
problem in the arm joints only, with no objects and no free joints. Limits: ``ConfigurationLimit`` (the
arm's joint ranges from the same file, which are the robot's joint limits) and a ``VelocityLimit`` on
every arm joint; both are passed explicitly (mink's default rebuilds them every call). QP solver: daqp.

Tasks: a ``FrameTask`` on the hand frame (position cost 1 per m, orientation cost 1 per rad) and a light
``PostureTask`` towards a given arm configuration (the plan's grasp joints on the approach), which settles
the redundant arm's null space, so that at the end of the line the arm converges to the planned joints.
"""

from __future__ import annotations

import copy
import functools
import xml.etree.ElementTree as ET

import numpy as np

from kinematics import Robot
from sim.errors import SimError, import_sim_package
from sim.mujoco_state import mat_to_quat

__all__ = ["ArmDiffIK", "PoseLine", "arm_only_xml", "interpolate_pose"]

QP_SOLVER = "daqp"


def _fmt(v) -> str:
    return " ".join(f"{float(x):.12g}" for x in np.ravel(v))


def arm_only_xml(robot: Robot, transform_base_to_world: np.ndarray) -> str:
    """MJCF of the robot's model file with its base at ``transform_base_to_world`` and no hand joints
    (no actuators, equalities, contacts or keyframes either: a kinematic model)."""
    root = ET.parse(robot.model_path).getroot()
    hand_root = robot.metadata.hand_root_body
    out = ET.Element("mujoco", model=f"{robot.name}_arm_ik")
    for tag in ("compiler", "default"):
        el = root.find(tag)
        if el is not None:
            out.append(copy.deepcopy(el))
    T = np.asarray(transform_base_to_world, dtype=float)
    wb = ET.SubElement(out, "worldbody")
    mount = ET.SubElement(wb, "body", name="robot_mount", pos=_fmt(T[:3, 3]), quat=_fmt(mat_to_quat(T[:3, :3])))
    for child in root.find("worldbody"):
        mount.append(copy.deepcopy(child))
    hand = next((b for b in mount.iter("body") if b.get("name") == hand_root), None)
    if hand is None:
        raise SimError(f"{robot.model_path}: no body {hand_root!r} (the hand metadata's hand_root_body)")
    for parent in list(hand.iter()):
        for j in [c for c in parent if c.tag in ("joint", "freejoint")]:
            parent.remove(j)
    return ET.tostring(out, encoding="unicode")


@functools.lru_cache(maxsize=8)
def _arm_model(xml: str):
    """The compiled arm-only model (cached by its MJCF text: robot file and base pose)."""
    import mujoco

    return mujoco.MjModel.from_xml_string(xml)


class PoseLine:
    """The straight line from pose ``T_a`` to pose ``T_b`` (4x4): :meth:`at` ``s`` in [0, 1] puts the origin on
    the segment and the rotation on the geodesic between the two (slerp: ``R_a exp(s log(R_a^T R_b))``)."""

    def __init__(self, T_a: np.ndarray, T_b: np.ndarray):
        from scipy.spatial.transform import Rotation

        self.T_a, self.T_b = np.asarray(T_a, dtype=float), np.asarray(T_b, dtype=float)
        self.rotvec = Rotation.from_matrix(self.T_a[:3, :3].T @ self.T_b[:3, :3]).as_rotvec()  # in frame a

    def at(self, s: float) -> np.ndarray:
        T = np.eye(4)
        T[:3, 3] = (1 - s) * self.T_a[:3, 3] + s * self.T_b[:3, 3]
        T[:3, :3] = self.T_a[:3, :3] @ _rodrigues(s * self.rotvec)
        return T


def _rodrigues(w: np.ndarray) -> np.ndarray:
    """exp of the rotation vector ``w`` (rad) as a 3x3 matrix."""
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.eye(3)
    k = w / angle
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


def interpolate_pose(T_a: np.ndarray, T_b: np.ndarray, s: float) -> np.ndarray:
    """The pose a fraction ``s`` along the straight line from ``T_a`` to ``T_b`` (:class:`PoseLine`)."""
    return PoseLine(T_a, T_b).at(s)


class ArmDiffIK:
    """mink differential IK of ``robot``'s arm (base at ``transform_base_to_world``), state: a reference arm
    configuration that :meth:`step` moves towards a hand-frame target.

    ``max_joint_speed``: rad/s (m/s for prismatic joints), the ``VelocityLimit`` of every arm joint.
    """

    def __init__(self, robot: Robot, transform_base_to_world: np.ndarray, max_joint_speed: float):
        self.mink = mink = import_sim_package("mink", "the harness's Cartesian motion (sim.diffik)")
        self.robot = robot
        T = np.asarray(transform_base_to_world, dtype=float)
        self.model = _arm_model(arm_only_xml(robot, T))
        meta = robot.metadata
        if self.model.nv != robot.n_arm:
            raise SimError(
                f"{robot.model_path}: the arm-only model has {self.model.nv} dofs, expected {robot.n_arm} (arm_joints)"
            )
        self.qadr = np.array([self.model.joint(j).qposadr[0] for j in meta.arm_joints])
        self.configuration = mink.Configuration(self.model)
        self.frame_task = mink.FrameTask(meta.hand_frame, "body", position_cost=1.0, orientation_cost=1.0)
        self.posture_task = mink.PostureTask(self.model, cost=1e-2)
        self.limits = [
            mink.ConfigurationLimit(self.model),
            mink.VelocityLimit(self.model, {j: max_joint_speed for j in meta.arm_joints}),
        ]

    def reset(self, q_arm, q_posture=None) -> None:
        """Start from arm joints ``q_arm``; the posture task pulls towards ``q_posture`` (default ``q_arm``)."""
        q = np.zeros(self.model.nq)
        lo, hi = self.model.jnt_range[:, 0], self.model.jnt_range[:, 1]
        q[self.qadr] = np.clip(np.asarray(q_arm, dtype=float), lo, hi)
        self.configuration.update(q)
        target = np.zeros(self.model.nq)
        target[self.qadr] = q[self.qadr] if q_posture is None else np.asarray(q_posture, dtype=float)
        self.posture_task.set_target(target)

    @property
    def q_arm(self) -> np.ndarray:
        """The reference arm joints (the arm's order of ``arm_joints``)."""
        return self.configuration.q[self.qadr].copy()

    def hand_pose(self) -> np.ndarray:
        """``transform_hand_to_world`` of the reference configuration."""
        meta = self.robot.metadata
        return self.configuration.get_transform_frame_to_world(meta.hand_frame, "body").as_matrix()

    def step(self, transform_hand_to_world_target: np.ndarray, dt: float) -> np.ndarray:
        """One differential-IK step of ``dt`` seconds towards the hand target; returns the new reference arm
        joints. A QP failure keeps the reference where it is (reported by :meth:`step` returning it)."""
        mink = self.mink
        self.frame_task.set_target(mink.SE3.from_matrix(np.asarray(transform_hand_to_world_target, dtype=float)))
        try:
            v = mink.solve_ik(
                self.configuration,
                [self.frame_task, self.posture_task],
                dt,
                QP_SOLVER,
                damping=1e-6,
                limits=self.limits,
            )
        except mink.NoSolutionFound:
            return self.q_arm
        self.configuration.integrate_inplace(v, dt)
        return self.q_arm
