"""The :class:`Robot`: a robot folder loaded into Pinocchio (kinematics) and coal (collision geometry).

Frames: every pose is ``transform_<frame>_to_world`` (4x4, metres). The robot's base sits at
:attr:`Robot.transform_base_to_world` (identity unless a scene moves it). ``theta`` is the configuration the
paper optimises: the arm joints followed by the actuated hand dofs; :meth:`Robot.expand` maps it to the full
joint vector ``q`` of the model, applying the couplings of the hand metadata (``q = E @ theta + b``: ``E`` the
coupling scales, ``b`` the coupling offsets, e.g. the BarrettHand distal link's fixed 42 degrees).
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from kinematics._checks import as_finite_array, as_transform, check_mjcf, mujoco_complaint
from kinematics.errors import InputError, RobotModelError, RobotNotFoundError
from kinematics.metadata import HALF_TURN, METADATA_FILE, HandMetadata, load_metadata

__all__ = ["JointLimits", "Robot", "load_robot"]

#: How close (m) the half-turned fingertips of a ``half_turn_symmetric`` hand must come to the fingertips.
HALF_TURN_TOLERANCE = 0.001


@dataclass(frozen=True)
class JointLimits:
    """Lower and upper bounds of theta, in radians (revolute) or metres (prismatic)."""

    lower: np.ndarray
    upper: np.ndarray

    def contains(self, theta: np.ndarray, tol: float = 1e-9) -> bool:
        """True when ``theta`` lies within the bounds (with tolerance ``tol``)."""
        return bool(np.all(theta >= self.lower - tol) and np.all(theta <= self.upper + tol))

    def clip(self, theta: np.ndarray) -> np.ndarray:
        return np.clip(theta, self.lower, self.upper)


def load_robot(name_or_path: str | Path) -> Robot:
    """Load a built-in robot by name (see ``robots.robot_names()``) or a user robot folder by path.

    Raises :class:`RobotNotFoundError` listing the known robots when the name is unknown and no such folder
    exists, and :class:`RobotModelError` naming the file and field when a folder is malformed.
    """
    import robots

    text = str(name_or_path)
    if text in robots.REGISTRY:
        return Robot(robots.robot_folder(text))
    path = Path(text).expanduser()
    if path.is_dir():
        return Robot(path)
    raise RobotNotFoundError(
        f"unknown robot {text!r}: not a built-in robot ({', '.join(robots.robot_names())}) and not a folder "
        f"holding {METADATA_FILE} and a model file (see docs/robots.md to add your own)"
    )


class Robot:
    """A robot arm with its hand: Pinocchio model, coal collision geometry and hand metadata."""

    def __init__(self, folder: str | Path):
        folder = Path(folder).resolve()
        self.folder = folder
        self.metadata: HandMetadata = load_metadata(folder / METADATA_FILE)
        meta = self.metadata
        self.name = meta.name
        self.model_path = folder / meta.model_file
        if not self.model_path.is_file():
            raise RobotModelError(
                f"{folder / METADATA_FILE}: field 'model_file' names {meta.model_file}, which does not exist"
            )
        check_mjcf(self.model_path)  # what Pinocchio passes over: missing files, inverted ranges, misspellings
        try:
            self.model = pin.buildModelFromMJCF(str(self.model_path))
            self.geom_model = pin.buildGeomFromMJCF(self.model, str(self.model_path), pin.COLLISION)
        except Exception as exc:  # Pinocchio raises plain RuntimeError/ValueError
            said = mujoco_complaint(self.model_path)  # MuJoCo's parser names the element and line where it can
            raise RobotModelError(
                f"{self.model_path}: Pinocchio could not parse the model: {exc}"
                + (f"; MuJoCo's parser says: {said}" if said else "")
            ) from exc
        self.data = self.model.createData()
        self.geom_data = pin.GeometryData(self.geom_model)
        self.transform_base_to_world = np.eye(4)

        self.joint_names: list[str] = list(self.model.names[1:])
        self._check_frames()
        self.expansion, self.expansion_offset = self._build_expansion()  # (nq, dof), (nq,)
        self._contraction = np.linalg.pinv(self.expansion)
        self.limits = self._build_limits()
        self.theta_home = self._read_home()
        self.hand_frame_id = self.frame_id(meta.hand_frame)
        self.fingertip_frame_ids = [self.frame_id(f) for f in meta.fingertip_frames]
        self._dir_frame_ids = [self.frame_id(d.frame) for d in meta.closing_directions]
        self._dir_axes = np.array([d.axis for d in meta.closing_directions])
        finger_bodies = set(meta.finger_bodies)
        self.geometry_names: list[str] = [g.name for g in self.geom_model.geometryObjects]
        self.geometry_bodies: list[str] = [
            self.model.frames[g.parentFrame].name for g in self.geom_model.geometryObjects
        ]
        self.finger_geometry: np.ndarray = np.array([b in finger_bodies for b in self.geometry_bodies])
        if meta.half_turn_symmetric:
            self._check_half_turn()

    # ------------------------------------------------------------------ structure
    @property
    def dof(self) -> int:
        """Dimension of theta (6 for katana_gripper, 11 for wam_barrett)."""
        return self.metadata.dof

    @property
    def nq(self) -> int:
        """Dimension of the full joint vector q (every joint of the model, couplings expanded)."""
        return self.model.nq

    @property
    def n_arm(self) -> int:
        return len(self.metadata.arm_joints)

    @property
    def theta_names(self) -> list[str]:
        """Names of theta's entries: the arm joints, then the hand dofs."""
        return list(self.metadata.arm_joints) + [d.name for d in self.metadata.hand_dofs]

    def _check_frames(self) -> None:
        meta, src = self.metadata, self.folder / METADATA_FILE
        names = set(self.joint_names)
        for j in meta.arm_joints:
            if j not in names:
                raise RobotModelError(f"{src}: field 'arm_joints' names {j!r}, not a joint of {self.model_path.name}")
        driven = set(meta.arm_joints)
        for d in meta.hand_dofs:
            for j in d.joints:
                if j not in names:
                    raise RobotModelError(
                        f"{src}: field 'hand_dofs[{d.name}].joints' names {j!r}, not a joint of {self.model_path.name}"
                    )
                if j in driven:
                    raise RobotModelError(f"{src}: joint {j!r} is driven twice (by 'arm_joints' or 'hand_dofs')")
                driven.add(j)
        if driven != names:
            raise RobotModelError(f"{src}: joints {sorted(names - driven)} are driven by no arm joint or hand dof")
        for field_name, frames in (
            ("hand_frame", [meta.hand_frame]),
            ("fingertip_frames", meta.fingertip_frames),
            ("finger_bodies", meta.finger_bodies),
            ("hand_root_body", [meta.hand_root_body]),
            ("closing_directions", [d.frame for d in meta.closing_directions]),
        ):
            for f in frames:
                if not self.model.existFrame(f):
                    raise RobotModelError(f"{src}: field '{field_name}' names {f!r}, not a body of the model")

    def _check_half_turn(self) -> None:
        """A hand declared ``half_turn_symmetric`` must have fingertips that the half turn about the approach axis
        maps onto each other (within ``HALF_TURN_TOLERANCE``) at its open, closed and pre-shape values."""
        meta, src = self.metadata, self.folder / METADATA_FILE
        lo, hi = meta.preshape_bounds()
        rows = np.array([[d.open for d in meta.hand_dofs], [d.closed for d in meta.hand_dofs], lo, hi])
        flip = np.diag(HALF_TURN)[:3]
        for row, tips in zip(rows, self.fingertips_in_hand(rows), strict=True):
            turned = tips * flip
            gap = np.linalg.norm(tips[:, None, :] - turned[None, :, :], axis=2).min(axis=1).max()
            if gap > HALF_TURN_TOLERANCE:
                raise RobotModelError(
                    f"{src}: field 'half_turn_symmetric' is true, but half a turn about the approach axis moves a "
                    f"fingertip {gap * 1000:.1f} mm from every fingertip at hand values {row.tolist()} (tolerance "
                    f"{HALF_TURN_TOLERANCE * 1000:.0f} mm); set it false for a hand whose fingers are not mirrored"
                )

    def _build_expansion(self) -> tuple[np.ndarray, np.ndarray]:
        """(E, b) of ``q = E @ theta + b``: the couplings' scales and offsets."""
        meta = self.metadata
        E = np.zeros((self.model.nq, self.dof))
        b = np.zeros(self.model.nq)
        for k, j in enumerate(meta.arm_joints):
            E[self.model.joints[self.model.getJointId(j)].idx_q, k] = 1.0
        for k, d in enumerate(meta.hand_dofs):
            for j, c in d.joints.items():
                iq = self.model.joints[self.model.getJointId(j)].idx_q
                E[iq, self.n_arm + k] = c
                b[iq] = d.offset(j)
        return E, b

    def _build_limits(self) -> JointLimits:
        meta, src = self.metadata, self.folder / METADATA_FILE
        lower, upper = np.empty(self.dof), np.empty(self.dof)
        for k, j in enumerate(meta.arm_joints):
            iq = self.model.joints[self.model.getJointId(j)].idx_q
            lower[k], upper[k] = self.model.lowerPositionLimit[iq], self.model.upperPositionLimit[iq]
        for k, d in enumerate(meta.hand_dofs):
            lower[self.n_arm + k], upper[self.n_arm + k] = d.lower, d.upper
            for j, c in d.joints.items():
                iq = self.model.joints[self.model.getJointId(j)].idx_q
                o = d.offset(j)
                lo, hi = sorted((c * d.lower + o, c * d.upper + o))
                if lo < self.model.lowerPositionLimit[iq] - 1e-6 or hi > self.model.upperPositionLimit[iq] + 1e-6:
                    raise RobotModelError(
                        f"{src}: field 'hand_dofs[{d.name}]': [lower, upper] * {c} + {o} = [{lo:.4f}, {hi:.4f}] "
                        f"leaves the range of joint {j!r} in {self.model_path.name}"
                    )
        return JointLimits(lower, upper)

    def _read_home(self) -> np.ndarray:
        src = self.model_path
        key = ET.parse(src).getroot().find(f"./keyframe/key[@name='{self.metadata.home_keyframe}']")
        if key is None or "qpos" not in key.attrib:
            raise RobotModelError(
                f"{src}: no <key name='{self.metadata.home_keyframe}' qpos=...> (field 'home_keyframe' of hand.json)"
            )
        qpos = np.array([float(v) for v in key.attrib["qpos"].split()])
        if qpos.shape != (self.nq,):
            raise RobotModelError(
                f"{src}: keyframe '{self.metadata.home_keyframe}' qpos has {qpos.size} values, not {self.nq}"
            )
        return self.contract(qpos)

    # ------------------------------------------------------------------ theta <-> q
    def check_theta(self, theta, name: str = "theta") -> np.ndarray:
        """Validate one configuration: shape ``(dof,)``, finite. Raises InputError naming ``name``."""
        return as_finite_array(theta, name, (self.dof,))

    def expand(self, theta) -> np.ndarray:
        """theta ``(dof,)`` or ``(N, dof)`` -> full joint vector q ``(nq,)`` or ``(N, nq)``, couplings applied
        (``q = E @ theta + b``, scales and offsets of the hand metadata)."""
        if np.ndim(theta) == 2:
            return as_finite_array(theta, "theta", (None, self.dof)) @ self.expansion.T + self.expansion_offset
        return self.expansion @ self.check_theta(theta) + self.expansion_offset

    def contract(self, q) -> np.ndarray:
        """Full joint vector q -> theta (least squares through the couplings; exact when q respects them)."""
        q = as_finite_array(q, "q", (self.nq,))
        return self._contraction @ (q - self.expansion_offset)

    def set_base(self, transform_base_to_world) -> None:
        """Place the robot's base in the world (4x4 rigid transform)."""
        self.transform_base_to_world = as_transform(transform_base_to_world, "transform_base_to_world")

    def placed(self, transform_base_to_world) -> Robot:
        """A copy of this robot standing at ``transform_base_to_world`` (4x4), without re-parsing its model:
        it shares the (read-only) models and metadata, and has its own Pinocchio data and base pose."""
        other = copy.copy(self)
        other.data = self.model.createData()
        other.geom_data = pin.GeometryData(self.geom_model)
        other.set_base(transform_base_to_world)
        return other

    # ------------------------------------------------------------------ forward kinematics
    def forward_kinematics(self, theta) -> None:
        """Run FK at theta and update every frame placement in ``self.data`` (Pinocchio, base frame)."""
        q = self.expand(theta)
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)

    def _world(self, se3: pin.SE3) -> np.ndarray:
        return self.transform_base_to_world @ se3.homogeneous

    def frame_id(self, frame: str) -> int:
        """Pinocchio frame index of a body of the model (body frames win over same-named joint frames)."""
        if self.model.existFrame(frame, pin.FrameType.BODY):
            return self.model.getFrameId(frame, pin.FrameType.BODY)
        if self.model.existFrame(frame):
            return self.model.getFrameId(frame)
        raise InputError(f"frame {frame!r} is not a body of {self.name} (bodies: {self.body_names()})")

    def body_names(self) -> list[str]:
        return [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]

    def frame_pose(self, theta, frame: str) -> np.ndarray:
        """``transform_<frame>_to_world`` (4x4) of a body/frame of the model at ``theta``."""
        fid = self.frame_id(frame)
        self.forward_kinematics(theta)
        return self._world(self.data.oMf[fid])

    def hand_pose(self, theta) -> np.ndarray:
        """``transform_hand_to_world`` (4x4): origin the hand centre, axes approach, closing, lateral."""
        self.forward_kinematics(theta)
        return self._world(self.data.oMf[self.hand_frame_id])

    def fingertip_positions(self, theta) -> np.ndarray:
        """Fingertip positions in the world frame, ``(n_fingertips, 3)`` in metres."""
        self.forward_kinematics(theta)
        return np.array([self._world(self.data.oMf[i])[:3, 3] for i in self.fingertip_frame_ids])

    def fingertips_in_hand(self, hand_rows) -> np.ndarray:
        """Fingertip positions in the hand frame (approach, closing, lateral; m), ``(S, n_fingertips, 3)``, for
        each row of hand dof values ``(S, n_hand)`` (the arm does not move the tips in the hand frame). One
        input check for all rows and only the frames used: the sampler calls this thousands of times a plan."""
        n_hand = self.dof - self.n_arm
        rows = np.asarray(hand_rows, dtype=np.float64)
        if rows.ndim != 2 or rows.shape[1] != n_hand or not np.isfinite(rows).all():
            rows = as_finite_array(hand_rows, "hand_rows", (None, n_hand))  # raises, naming the input
        out = np.empty((len(rows), len(self.fingertip_frame_ids), 3))
        # q = E theta + b with the arm at zero: the hand columns of E only (each hand q has one coupled dof)
        q_rows = rows @ self.expansion[:, self.n_arm :].T + self.expansion_offset
        model, data = self.model, self.data
        for k, q in enumerate(q_rows):
            pin.forwardKinematics(model, data, q)
            hand = pin.updateFramePlacement(model, data, self.hand_frame_id)
            tips = np.array([pin.updateFramePlacement(model, data, i).translation for i in self.fingertip_frame_ids])
            out[k] = (tips - hand.translation) @ hand.rotation
        return out

    def closing_directions(self, theta) -> np.ndarray:
        """Finger closing directions f_j in the world frame, ``(n_directions, 3)``, unit vectors."""
        self.forward_kinematics(theta)
        R_base = self.transform_base_to_world[:3, :3]
        rots = [self.data.oMf[i].rotation for i in self._dir_frame_ids]
        return np.array([R_base @ R @ a for R, a in zip(rots, self._dir_axes, strict=True)])

    def all_frame_poses(self, theta) -> dict[str, np.ndarray]:
        """Every body frame's ``transform_<body>_to_world`` at ``theta`` (BODY frames of the model)."""
        self.forward_kinematics(theta)
        return {
            f.name: self._world(self.data.oMf[i])
            for i, f in enumerate(self.model.frames)
            if f.type == pin.FrameType.BODY
        }

    def geometry_poses(self, theta) -> np.ndarray:
        """World placements of every collision geometry, ``(n_geometries, 4, 4)``, in model order."""
        q = self.expand(theta)
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geom_model, self.geom_data)
        return np.array([self.transform_base_to_world @ m.homogeneous for m in self.geom_data.oMg])

    def frame_jacobian(self, theta, frame: str) -> np.ndarray:
        """Jacobian ``(6, dof)`` of ``frame``'s velocity w.r.t. theta: rows [linear; angular], world-aligned.

        Linear rows: d(origin in world)/d(theta) in m per unit of theta; angular rows: the world angular
        velocity per unit rate of theta. Couplings are included (chain rule through ``expand``).
        """
        q = self.expand(theta)
        fid = self.frame_id(frame)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacement(self.model, self.data, fid)
        J = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        R = self.transform_base_to_world[:3, :3]
        J = np.vstack([R @ J[:3], R @ J[3:]])
        return J @ self.expansion

    def random_theta(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Uniform random configurations within the limits, ``(dof,)`` or ``(n, dof)``."""
        size = (self.dof,) if n is None else (n, self.dof)
        return rng.uniform(self.limits.lower, self.limits.upper, size=size)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof}, folder={str(self.folder)!r})"
