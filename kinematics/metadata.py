"""The hand metadata file (``hand.json``) of a robot folder, parsed into typed dataclasses.

Every field is described in ``docs/robots.md``. A malformed file raises :class:`RobotModelError` naming the
file and the field. Units: metres and radians.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from kinematics.errors import RobotModelError

METADATA_FILE = "hand.json"
FORMAT_VERSION = 1


@dataclass(frozen=True)
class HandDof:
    """One actuated hand dof of theta and the joints it drives: ``q[joint] = coefficient * value``."""

    name: str
    joints: dict[str, float]
    actuator: str
    lower: float
    upper: float
    open: float
    closed: float
    closing: bool  # True when increasing the value closes the fingers (False for a spread dof)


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
    """Everything about a robot's hand that the model file does not say (DESIGN.md section 3)."""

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

    @property
    def dof(self) -> int:
        """Dimension of theta: arm joints + actuated hand dofs."""
        return len(self.arm_joints) + len(self.hand_dofs)


def load_metadata(path: Path) -> HandMetadata:
    """Parse ``path`` (a ``hand.json``); raise :class:`RobotModelError` naming the file and field."""
    path = Path(path)
    if not path.is_file():
        raise RobotModelError(f"{path}: missing hand metadata file (every robot folder needs {METADATA_FILE})")
    try:
        raw = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise RobotModelError(f"{path}: not valid JSON ({exc})") from exc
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
        lower, upper = sub.get("lower", float), sub.get("upper", float)
        if not lower < upper:
            raise RobotModelError(f"{path}: field 'hand_dofs[{i}]': lower ({lower}) must be below upper ({upper})")
        dofs.append(
            HandDof(
                name=sub.get("name", str),
                joints={str(k): float(v) for k, v in joints.items()},
                actuator=sub.get("actuator", str),
                lower=lower,
                upper=upper,
                open=sub.get("open", float),
                closed=sub.get("closed", float),
                closing=sub.get("closing", bool),
            )
        )
    dirs = []
    for i, d in enumerate(r.get("closing_directions", list)):
        sub = _Reader(path, d, f"closing_directions[{i}]")
        axis = sub.get("axis", list)
        if len(axis) != 3 or abs(sum(a * a for a in axis) - 1.0) > 1e-9:
            raise RobotModelError(f"{path}: field 'closing_directions[{i}].axis' must be a unit 3-vector")
        dirs.append(ClosingDirection(frame=sub.get("frame", str), axis=tuple(float(a) for a in axis)))
    vol = _Reader(path, r.get("enclosed_volume", dict), "enclosed_volume")
    enclosed = EnclosedVolume(*(_interval(path, vol, k) for k in ("approach", "closing", "lateral")))
    pre_raw = r.get("preshape", dict)
    names = {d.name for d in dofs}
    preshape = {}
    for k in pre_raw:
        if k not in names:
            raise RobotModelError(f"{path}: field 'preshape.{k}' names no hand dof (known: {sorted(names)})")
        preshape[k] = _interval(path, _Reader(path, pre_raw, "preshape"), k)
    meta = HandMetadata(
        name=r.get("name", str),
        description=r.get("description", str),
        model_file=r.get("model_file", str),
        home_keyframe=r.get("home_keyframe", str),
        arm_joints=tuple(r.get("arm_joints", list)),
        arm_actuators=tuple(r.get("arm_actuators", list)),
        hand_dofs=tuple(dofs),
        hand_root_body=r.get("hand_root_body", str),
        hand_frame=r.get("hand_frame", str),
        fingertip_frames=tuple(r.get("fingertip_frames", list)),
        finger_bodies=tuple(r.get("finger_bodies", list)),
        closing_directions=tuple(dirs),
        enclosed_volume=enclosed,
        hand_radius=_positive(path, r, "hand_radius"),
        pregrasp_standoff=_positive(path, r, "pregrasp_standoff"),
        max_finger_gap=_positive(path, r, "max_finger_gap"),
        preshape=preshape,
    )
    if len(meta.arm_actuators) != len(meta.arm_joints):
        raise RobotModelError(f"{path}: field 'arm_actuators' must list one actuator per arm joint")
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
