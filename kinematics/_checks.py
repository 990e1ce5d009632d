"""Argument validation shared by the kinematics package (wrong shapes, NaN/inf)."""

from __future__ import annotations

import numpy as np

from kinematics.errors import InputError


def as_finite_array(value, name: str, shape: tuple[int | None, ...]) -> np.ndarray:
    """Return ``value`` as a float64 array of ``shape`` (``None`` = any size), else raise InputError.

    The message names the argument, the shape expected and the one received, or where the NaN/inf is.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric with shape {_fmt(shape)}; got {type(value).__name__}") from exc
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape, strict=False)):
        raise InputError(f"{name} must have shape {_fmt(shape)}; got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))
        raise InputError(
            f"{name} contains {len(bad)} NaN/inf value(s), first at index {tuple(int(i) for i in bad[0])}; "
            "pass finite numbers"
        )
    return arr


def as_transform(value, name: str) -> np.ndarray:
    """Validate a 4x4 homogeneous transform (finite, rotation block orthonormal, last row 0 0 0 1)."""
    arr = as_finite_array(value, name, (4, 4))
    rot = arr[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0:
        raise InputError(f"{name} must be a rigid transform: its 3x3 rotation block is not a proper rotation")
    if not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0]):
        raise InputError(f"{name} must be homogeneous: last row must be [0, 0, 0, 1]; got {arr[3].tolist()}")
    return arr


def _fmt(shape: tuple[int | None, ...]) -> str:
    return "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


#: The elements MJCF allows inside ``<worldbody>`` and ``<body>`` (MuJoCo 3's schema): any other child there
#: is a misspelling that Pinocchio's parser skips without a word.
BODY_CHILDREN = frozenset(
    "inertial joint freejoint geom site camera light body frame composite flexcomp plugin attach replicate"
    " include".split()
)
#: Range attributes of these elements must be ``lower upper`` with lower <= upper.
_RANGES = {"joint": ("range",), "motor": ("ctrlrange", "forcerange"), "position": ("ctrlrange", "forcerange"),
           "velocity": ("ctrlrange", "forcerange"), "general": ("ctrlrange", "forcerange")}  # fmt: skip


def check_mjcf(path) -> None:
    """Check an MJCF model file for what Pinocchio's parser passes over or reports in other words: malformed
    XML (with the line), asset files that do not exist (every one named, with where it was looked for: the
    ``<compiler>``'s ``meshdir`` (meshes, height fields) / ``texturedir``, else ``assetdir``, relative to the
    model's folder), a range whose
    lower bound exceeds its upper one (joint ``range``, actuator ``ctrlrange`` / ``forcerange``), and elements
    MJCF does not allow inside a body (a misspelt ``<jiont>``, which Pinocchio drops, so that the keyframe no
    longer matches). Raises :class:`~kinematics.errors.RobotModelError` naming the file, the element and the fix."""
    import xml.etree.ElementTree as ET
    from pathlib import Path

    from kinematics.errors import RobotModelError

    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line, col = exc.position
        raise RobotModelError(f"{path}: not well-formed XML at line {line}, column {col + 1} ({exc})") from exc
    problems: list[str] = []

    def name_of(el) -> str:
        return f"<{el.tag}{' name=' + repr(el.get('name')) if el.get('name') else ''}>"

    compiler = root.find("compiler")
    folders = {}
    for kind in ("mesh", "texture", "hfield"):
        attr = "texturedir" if kind == "texture" else "meshdir"  # MuJoCo reads height fields from meshdir
        sub = (compiler.get(attr) or compiler.get("assetdir")) if compiler is not None else None
        folders[kind] = path.parent / sub if sub else path.parent
    missing = []
    for kind in ("mesh", "texture", "hfield"):
        for el in root.iter(kind):
            file = el.get("file")
            if file and not (folders[kind] / file).is_file() and not Path(file).is_file():
                missing.append(f"{file} ({name_of(el)}, looked for at {folders[kind] / file})")
    for el in root.iter("include"):
        if el.get("file") and not (path.parent / el.get("file")).is_file():
            missing.append(f"{el.get('file')} (<include>, looked for at {path.parent / el.get('file')})")
    if missing:
        problems.append(
            f"{len(missing)} asset file(s) missing: {'; '.join(missing)}. Put the files there or fix the "
            "'file' attributes (and the <compiler>'s meshdir)"
        )
    for tag, attrs in _RANGES.items():
        for el in root.iter(tag):
            for attr in attrs:
                text = el.get(attr)
                try:
                    lo, hi = (float(v) for v in text.split()) if text else (0.0, 0.0)
                except ValueError:
                    problems.append(f"{name_of(el)} has {attr}={text!r}: it must be two numbers, 'lower upper'")
                    continue
                if lo > hi:
                    problems.append(
                        f'{name_of(el)} has {attr}="{text}": the lower bound exceeds the upper one; swap them'
                    )
    for parent in [*root.iter("worldbody"), *root.iter("body")]:
        for child in parent:
            if isinstance(child.tag, str) and child.tag not in BODY_CHILDREN:
                where = "<worldbody>" if parent.tag == "worldbody" else name_of(parent)
                problems.append(
                    f"{name_of(child)} in {where} is not an MJCF body element (misspelt? a body holds "
                    f"{', '.join(sorted(BODY_CHILDREN - {'include'}))})"
                )
    if problems:
        raise RobotModelError(f"{path}: " + "; ".join(problems))


def mujoco_complaint(path) -> str | None:
    """MuJoCo's own parser's message about a model file (the first lines), or None where it parses the file or
    MuJoCo cannot be imported (it is optional here: kinematics runs without a simulator)."""
    try:
        import mujoco
    except Exception:  # noqa: BLE001  (no MuJoCo, or its GL backend fails on import: no second opinion)
        return None
    try:
        mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        return " ".join(str(exc).split())[:400]
    return None
