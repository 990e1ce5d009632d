"""The hand metadata file (``hand.json``) of a robot folder, parsed into typed dataclasses.

Every field is described in ``docs/robots.md``. A malformed file raises :class:`RobotModelError` naming the
file and the field. Units: metres and radians.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics.errors import RobotModelError

METADATA_FILE = "hand.json"
FORMAT_VERSION = 1
#: How an arm can orient its hand (``hand.json``'s ``arm_orientation``; see :attr:`HandMetadata.orients_freely`).
ARM_ORIENTATIONS = ("any", "vertical_plane")
#: Half a turn about the hand frame's x (approach) axis, on the right of a hand pose.
HALF_TURN = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class HandDof:
    """One actuated hand dof of theta and the joints it drives: ``q[joint] = scale * value + offset``.

    ``joints`` holds the scales (the coupling coefficients), ``offsets`` the constant offsets (radians or
    metres; 0 for a joint not listed there). In ``hand.json`` a joint's entry is either its scale (a number)
    or ``{"scale": s, "offset": o}``. The first joint is the one the dof's ``actuator`` drives.
    """

    name: str
    joints: dict[str, float]
    actuator: str
    lower: float
    upper: float
    open: float
    closed: float
    closing: bool  # True when increasing the value closes the fingers (False for a spread dof)
    offsets: dict[str, float] = field(default_factory=dict)

    def offset(self, joint: str) -> float:
        """Constant offset of ``joint`` in the coupling (0 when it has none)."""
        return self.offsets.get(joint, 0.0)

    def joint_positions(self, value: float) -> dict[str, float]:
        """The positions of this dof's joints at dof value ``value``: ``scale * value + offset`` per joint."""
        return {j: c * value + self.offsets.get(j, 0.0) for j, c in self.joints.items()}


#: How a finger drive holds after closing (:attr:`FingerDrive.hold`).
HOLD_MODES = ("position", "torque")


@dataclass(frozen=True)
class FingerDrive:
    """The finger drives' physical figures (used by the simulator's ``sim.finger_drive``; units SI).

    ``closing_speed``: speed of each closing dof's driven joint (rad/s or m/s) while it closes.
    ``primary_stall``: actuator force (N m or N) above which the driven joint stops (the BarrettHand's
    TorqueSwitch breakaway, or a gripper's grip-force limit); it then holds its position.
    ``coupled_speed``, ``coupled_stall``: after the driven joint stopped, the coupled joints (a distal link)
    keep closing at this speed until their torque exceeds ``coupled_stall``; ``None`` when the hand has no
    breakaway (the coupled joints stop with the driven one).
    ``grip_lever``: ``primary_stall`` per newton of grip force (the force each finger presses on the object),
    so that a grip force F stands for a stall of F x ``grip_lever`` (``sim.finger_drive.HandDrive.set_stall_force``);
    e.g. 2 L (m) for two coupled fingers on one revolute drive pressing at a lever L; ``None`` when not stated.
    ``hold``: how a stopped driven joint holds after closing (:data:`HOLD_MODES`): ``"position"`` (the default), where
    it stopped, as a drive that is not backdrivable does (the BarrettHand's worm gears), so that a finger whose
    object slips away presses less; ``"torque"``, on with the stall, as a motor commanded to its closed position under
    a torque limit does, so that the finger follows the object.
    """

    closing_speed: float
    primary_stall: float
    coupled_speed: float | None = None
    coupled_stall: float | None = None
    grip_lever: float | None = None
    hold: str = "position"


@dataclass(frozen=True)
class ClosingDirection:
    """A finger closing direction f_j: ``axis`` (unit, in ``frame``'s coordinates) moved by FK."""

    frame: str
    axis: tuple[float, float, float]


@dataclass(frozen=True)
class EnclosedVolume:
    """Box in the hand frame (x = approach, y = closing, z = lateral), in metres, enclosed by the hand."""

    approach: tuple[float, float]
    closing: tuple[float, float]
    lateral: tuple[float, float]


@dataclass(frozen=True)
class HandMetadata:
    """Everything about a robot's hand that the model file does not say (docs/robots.md)."""

    name: str
    description: str
    model_file: str
    home_keyframe: str
    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    hand_dofs: tuple[HandDof, ...]
    hand_root_body: str
    hand_frame: str
    fingertip_frames: tuple[str, ...]
    finger_bodies: tuple[str, ...]
    closing_directions: tuple[ClosingDirection, ...]
    enclosed_volume: EnclosedVolume
    hand_radius: float
    pregrasp_standoff: float
    max_finger_gap: float
    preshape: dict[str, tuple[float, float]] = field(default_factory=dict)
    drive: FingerDrive | None = None
    arm_orientation: str = "any"
    half_turn_symmetric: bool = False  # the hand grasps the same turned half a turn about its approach axis

    @property
    def dof(self) -> int:
        """Dimension of theta: arm joints + actuated hand dofs."""
        return len(self.arm_joints) + len(self.hand_dofs)

    @property
    def orients_freely(self) -> bool:
        """True where the arm reaches any hand orientation near a reachable pose (``arm_orientation`` "any",
        a 6- or 7-dof arm); False for an arm whose approach axis stays in the vertical plane through its base
        and the hand centre (``"vertical_plane"``, a 5-dof arm like the Katana's)."""
        return self.arm_orientation == "any"

    def transform_half_turn(self, transform_hand_to_world) -> np.ndarray:
        """The hand pose ``transform_hand_to_world`` (4x4) turned half a turn about its approach axis (the hand
        frame's x): same origin and approach, closing and lateral axes reversed. For a ``half_turn_symmetric``
        hand it is the same grasp."""
        return np.asarray(transform_hand_to_world, dtype=np.float64) @ HALF_TURN

    def preshape_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of each hand dof's pre-shape, in ``hand_dofs`` order (rad or m): the ``preshape``
        range where the metadata names one, the dof's ``open`` value otherwise."""
        lo = np.array([self.preshape.get(d.name, (d.open, d.open))[0] for d in self.hand_dofs], dtype=np.float64)
        hi = np.array([self.preshape.get(d.name, (d.open, d.open))[1] for d in self.hand_dofs], dtype=np.float64)
        return lo, hi

    def transform_pregrasp_to_world(self, transform_hand_to_world) -> np.ndarray:
        """The pre-grasp hand pose of a grasp: the hand backed off ``pregrasp_standoff`` (m) along its approach
        axis (the hand frame's x), same rotation. ``transform_hand_to_world`` is the grasp's 4x4 hand pose."""
        T = np.array(transform_hand_to_world, dtype=np.float64)
        T[:3, 3] -= self.pregrasp_standoff * T[:3, 0]
        return T


def load_metadata(path: Path) -> HandMetadata:
    """Parse ``path`` (a ``hand.json``); raise :class:`RobotModelError` naming the file and field."""
    path = Path(path)
    if not path.is_file():
        raise RobotModelError(f"{path}: missing hand metadata file (every robot folder needs {METADATA_FILE})")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise RobotModelError(f"{path}: not valid JSON ({exc})") from exc
    except UnicodeDecodeError as exc:  # binary data: not a text file
        raise RobotModelError(
            f"{path}: not a JSON text file (not UTF-8 at byte {exc.start}); write it as UTF-8 JSON"
        ) from exc
    if not isinstance(raw, dict):
        raise RobotModelError(f"{path}: top level must be a JSON object")
    r = _Reader(path, raw)
    version = r.get("format_version", int)
    if version != FORMAT_VERSION:
        raise RobotModelError(f"{path}: field 'format_version' is {version}; this version reads {FORMAT_VERSION}")
    dofs = []
    for i, d in enumerate(r.get("hand_dofs", list)):
        sub = _Reader(path, d, f"hand_dofs[{i}]")
        joints = sub.get("joints", dict)
        if not joints:
            raise RobotModelError(f"{path}: field 'hand_dofs[{i}].joints' must name at least one joint")
        scales, offsets = _couplings(path, joints, f"hand_dofs[{i}].joints")
        lower, upper = sub.get("lower", float), sub.get("upper", float)
        if not lower < upper:
            raise RobotModelError(f"{path}: field 'hand_dofs[{i}]': lower ({lower}) must be below upper ({upper})")
        for key in ("open", "closed"):  # the dof's range is checked against the model's joint limits at load
            v = sub.get(key, float)
            if not lower <= v <= upper:
                raise RobotModelError(
                    f"{path}: field 'hand_dofs[{i}].{key}' is {v}, outside the dof's range [lower, upper] = "
                    f"[{lower}, {upper}]"
                )
        dofs.append(
            HandDof(
                name=sub.get("name", str),
                joints=scales,
                actuator=sub.get("actuator", str),
                lower=lower,
                upper=upper,
                open=sub.get("open", float),
                closed=sub.get("closed", float),
                closing=sub.get("closing", bool),
                offsets=offsets,
            )
        )
    dirs = []
    for i, d in enumerate(r.get("closing_directions", list)):
        sub = _Reader(path, d, f"closing_directions[{i}]")
        axis = sub.get("axis", list)
        if not all(isinstance(a, int | float) and not isinstance(a, bool) for a in axis):
            raise RobotModelError(f"{path}: field 'closing_directions[{i}].axis' must be 3 numbers; got {axis!r}")
        if len(axis) != 3 or abs(sum(a * a for a in axis) - 1.0) > 1e-9:
            raise RobotModelError(f"{path}: field 'closing_directions[{i}].axis' must be a unit 3-vector")
        dirs.append(ClosingDirection(frame=sub.get("frame", str), axis=tuple(float(a) for a in axis)))
    vol = _Reader(path, r.get("enclosed_volume", dict), "enclosed_volume")
    enclosed = EnclosedVolume(*(_interval(path, vol, k) for k in ("approach", "closing", "lateral")))
    pre_raw = r.get("preshape", dict)
    names = {d.name for d in dofs}
    preshape = {}
    for k in pre_raw:
        if k == "comment":
            continue
        if k not in names:
            raise RobotModelError(f"{path}: field 'preshape.{k}' names no hand dof (known: {sorted(names)})")
        preshape[k] = _interval(path, _Reader(path, pre_raw, "preshape"), k)
        d = next(d for d in dofs if d.name == k)
        if preshape[k][0] < d.lower or preshape[k][1] > d.upper:
            raise RobotModelError(
                f"{path}: field 'preshape.{k}' is {list(preshape[k])}, outside the dof's range [{d.lower}, {d.upper}]"
            )
    meta = HandMetadata(
        name=r.get("name", str),
        description=r.get("description", str),
        model_file=r.get("model_file", str),
        home_keyframe=r.get("home_keyframe", str),
        arm_joints=_names(path, r, "arm_joints"),
        arm_actuators=_names(path, r, "arm_actuators"),
        hand_dofs=tuple(dofs),
        hand_root_body=r.get("hand_root_body", str),
        hand_frame=r.get("hand_frame", str),
        fingertip_frames=_names(path, r, "fingertip_frames"),
        finger_bodies=_names(path, r, "finger_bodies"),
        closing_directions=tuple(dirs),
        enclosed_volume=enclosed,
        hand_radius=_positive(path, r, "hand_radius"),
        pregrasp_standoff=_positive(path, r, "pregrasp_standoff"),
        max_finger_gap=_positive(path, r, "max_finger_gap"),
        preshape=preshape,
        drive=_drive(path, r) if "drive" in r.raw else None,
        arm_orientation=_arm_orientation(path, r),
        half_turn_symmetric=_flag(path, r, "half_turn_symmetric"),
    )
    if len(meta.arm_actuators) != len(meta.arm_joints):
        nj, na = len(meta.arm_joints), len(meta.arm_actuators)
        short, long_ = ("arm_joints", "arm_actuators") if nj < na else ("arm_actuators", "arm_joints")
        lacking = sorted(set(getattr(meta, long_)) - set(getattr(meta, short)))
        hint = f"; '{short}' lacks {lacking}, which '{long_}' names" if lacking and len(lacking) == abs(nj - na) else ""
        raise RobotModelError(
            f"{path}: field '{short}' is shorter than '{long_}' ('arm_joints' lists {nj} joints, 'arm_actuators' "
            f"{na} actuators; one actuator per arm joint, in the same order){hint}"
        )
    if not meta.closing_directions:
        raise RobotModelError(f"{path}: field 'closing_directions' must list at least one direction")
    return meta


class _Reader:
    def __init__(self, path: Path, raw, prefix: str = ""):
        if not isinstance(raw, dict):
            raise RobotModelError(f"{path}: field '{prefix}' must be a JSON object")
        self.path, self.raw, self.prefix = path, raw, prefix

    def _name(self, key: str) -> str:
        return f"{self.prefix}.{key}" if self.prefix else key

    def get(self, key: str, kind: type):
        if key not in self.raw:
            raise RobotModelError(f"{self.path}: missing field '{self._name(key)}'")
        value = self.raw[key]
        if kind is float and isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise RobotModelError(
                f"{self.path}: field '{self._name(key)}' must be {kind.__name__}; got {type(value).__name__}"
            )
        return value


def _couplings(path: Path, joints: dict, where: str) -> tuple[dict[str, float], dict[str, float]]:
    """``{joint: scale | {"scale": s, "offset": o}}`` -> (scales, non-zero offsets)."""
    scales, offsets = {}, {}
    for j, v in joints.items():
        if isinstance(v, int | float) and not isinstance(v, bool):
            scales[str(j)] = float(v)
            continue
        ok = isinstance(v, dict) and set(v) <= {"scale", "offset"} and "scale" in v
        ok = ok and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v.values())
        if not ok:
            raise RobotModelError(
                f'{path}: field \'{where}.{j}\' must be a number (the scale) or {{"scale": s, "offset": o}} '
                f"(q[joint] = scale * value + offset); got {v!r}"
            )
        scales[str(j)] = float(v["scale"])
        if float(v.get("offset", 0.0)) != 0.0:
            offsets[str(j)] = float(v["offset"])
    return scales, offsets


def _drive(path: Path, r: _Reader) -> FingerDrive:
    d = _Reader(path, r.get("drive", dict), "drive")
    out = {}
    for key in ("closing_speed", "primary_stall", "coupled_speed", "coupled_stall", "grip_lever"):
        if key in ("coupled_speed", "coupled_stall", "grip_lever") and d.raw.get(key) is None:
            out[key] = None
            continue
        value = d.get(key, float)
        if not value > 0:
            raise RobotModelError(f"{path}: field 'drive.{key}' must be positive; got {value}")
        out[key] = value
    if (out["coupled_speed"] is None) != (out["coupled_stall"] is None):
        raise RobotModelError(f"{path}: fields 'drive.coupled_speed' and 'drive.coupled_stall' go together")
    hold = d.raw.get("hold", "position")
    if hold not in HOLD_MODES:
        raise RobotModelError(f"{path}: field 'drive.hold' must be one of {', '.join(HOLD_MODES)}; got {hold!r}")
    return FingerDrive(**out, hold=hold)


def _names(path: Path, r: _Reader, key: str) -> tuple[str, ...]:
    value = r.get(key, list)
    if not all(isinstance(v, str) for v in value):
        raise RobotModelError(f"{path}: field '{key}' must be a list of names (strings); got {value!r}")
    return tuple(value)


def _interval(path: Path, r: _Reader, key: str) -> tuple[float, float]:
    value = r.get(key, list)
    if len(value) != 2 or not all(isinstance(v, int | float) for v in value) or value[0] > value[1]:
        raise RobotModelError(f"{path}: field '{r._name(key)}' must be [low, high] with low <= high")
    return float(value[0]), float(value[1])


def _positive(path: Path, r: _Reader, key: str) -> float:
    value = r.get(key, float)
    if not value > 0:
        raise RobotModelError(f"{path}: field '{key}' must be positive (metres); got {value}")
    return value


def _flag(path: Path, r, key: str) -> bool:
    value = r.raw.get(key, False)
    if not isinstance(value, bool):
        raise RobotModelError(f"{path}: field '{key}' must be true or false; got {value!r}")
    return value


def _arm_orientation(path: Path, r) -> str:
    value = r.raw.get("arm_orientation", "any")
    if value not in ARM_ORIENTATIONS:
        raise RobotModelError(
            f"{path}: field 'arm_orientation' is {value!r}; use one of {list(ARM_ORIENTATIONS)} ('any' for a 6- or "
            "7-dof arm that orients the hand freely, 'vertical_plane' for a 5-dof arm whose approach stays in the "
            "vertical plane through its base)"
        )
    return value
