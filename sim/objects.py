"""Procedural objects: the paper's training classes, its 13 novel test classes, a few scene extras, and the
validation-only shapes (:data:`VALIDATION_CLASSES`).

Every object is a set of convex primitives (concave shapes such as bowls, helmets, boots, coils and tubes are
composed of boxes and capsules), with a mass drawn from a per-class range (0.02 .. 1.0 kg), a
per-class friction (the object's geoms have priority, so their friction is the one used), and a colour.
The object frame's origin is the centre of its bounding box; z is up in its resting pose.

Sizes are relative to the hand (docs/harness.md): ``small`` fits inside the hand (longest extent up to
:data:`HAND_SIZE`), ``medium`` is 1.5-3 times the hand, ``large`` is bigger. Every class keeps one graspable
dimension of at most 7 cm, as the objects of the paper had (a rim, a shaft, an edge).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from sim.errors import ObjectError

__all__ = [
    "CLASSES",
    "EXTRA_CLASSES",
    "HAND_SIZE",
    "NOVEL_CLASSES",
    "TRAINING_CLASSES",
    "VALIDATION_CLASSES",
    "ObjectSpec",
    "Primitive",
    "make_object",
    "size_class_of",
]

#: Reference hand size in metres (the BarrettHand's span): small objects fit within it.
HAND_SIZE = 0.12
TRAINING_CLASSES = ("plate", "bowl", "block")
NOVEL_CLASSES = (
    "ball",
    "apple",
    "gamepad",
    "cd_container",
    "helmet",
    "ski_boot",
    "plate_bundle",
    "box",
    "robot_arm_link",
    "cardboard_tube",
    "foam",
    "styrofoam",
    "coil_of_wire",
)
EXTRA_CLASSES = ("mug", "rock")  # in the clutter and dishwasher scenes and the harness calibration
#: Validation-only shapes (``benchmarks.table1``'s option ``classes``): neither trained on nor tested.
VALIDATION_CLASSES = ("upturned_bowl", "visored_dome")


@dataclass(frozen=True)
class Primitive:
    """One convex piece in the object frame: MuJoCo geom ``kind`` and ``size``; mesh pieces carry vertices."""

    kind: str  # box | sphere | capsule | cylinder | ellipsoid | mesh
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)  # w, x, y, z
    vertices: np.ndarray | None = None

    def volume(self) -> float:
        s = self.size
        if self.kind == "box":
            return 8 * s[0] * s[1] * s[2]
        if self.kind == "sphere":
            return 4 / 3 * np.pi * s[0] ** 3
        if self.kind == "capsule":
            return np.pi * s[0] ** 2 * 2 * s[1] + 4 / 3 * np.pi * s[0] ** 3
        if self.kind == "cylinder":
            return np.pi * s[0] ** 2 * 2 * s[1]
        if self.kind == "ellipsoid":
            return 4 / 3 * np.pi * s[0] * s[1] * s[2]
        if self.kind == "mesh":
            from scipy.spatial import ConvexHull

            return float(ConvexHull(self.vertices).volume)
        raise ObjectError(f"unknown primitive kind {self.kind!r}")

    def local_points(self) -> np.ndarray:
        """Points bounding the piece in its own frame (box corners of its local AABB, or mesh vertices)."""
        s = self.size
        if self.kind == "mesh":
            return np.asarray(self.vertices)
        if self.kind == "box":
            h = np.array(s)
        elif self.kind == "sphere":
            h = np.array([s[0]] * 3)
        elif self.kind in ("capsule",):
            h = np.array([s[0], s[0], s[1] + s[0]])
        elif self.kind == "cylinder":
            h = np.array([s[0], s[0], s[1]])
        else:
            h = np.array(s)
        return np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]) * h

    def object_points(self) -> np.ndarray:
        R = Rotation.from_quat([self.quat[1], self.quat[2], self.quat[3], self.quat[0]]).as_matrix()
        return self.local_points() @ R.T + np.array(self.pos)


@dataclass(frozen=True)
class ObjectSpec:
    """A generated object. ``extents`` is its bounding-box size (m) in the object frame."""

    name: str
    object_class: str
    size_class: str
    parts: tuple[Primitive, ...]
    mass: float  # kg
    friction: float
    rgba: tuple[float, float, float, float]
    extents: tuple[float, float, float]

    @property
    def half_height(self) -> float:
        return self.extents[2] / 2

    def mjcf_body(self, body_name: str, pos, quat, condim: int = 4, torsional: float = 0.02) -> str:
        """MJCF ``<body>`` with a free joint and every piece as a geom (density gives the exact mass)."""
        density = self.mass / sum(p.volume() for p in self.parts)
        rgba = " ".join(f"{c:g}" for c in self.rgba)
        geoms = []
        for i, p in enumerate(self.parts):
            common = (
                f'name="{body_name}/g{i}" pos="{_f(p.pos)}" quat="{_f(p.quat)}" rgba="{rgba}" density="{density:.8g}" '
                f'condim="{condim}" friction="{self.friction:g} {torsional:g} 0.0001" priority="1"'
            )
            if p.kind == "mesh":
                geoms.append(f'<geom type="mesh" mesh="{body_name}/m{i}" {common}/>')
            else:
                geoms.append(f'<geom type="{p.kind}" size="{_f(p.size)}" {common}/>')
        return (
            f'<body name="{body_name}" pos="{_f(pos)}" quat="{_f(quat)}"><freejoint name="{body_name}/free"/>'
            + "".join(geoms)
            + "</body>"
        )

    def mjcf_assets(self, body_name: str) -> list[str]:
        """``<mesh>`` assets of the mesh pieces (none for primitive-only objects)."""
        out = []
        for i, p in enumerate(self.parts):
            if p.kind == "mesh":
                v = " ".join(f"{x:.6g}" for x in np.asarray(p.vertices).ravel())
                out.append(f'<mesh name="{body_name}/m{i}" vertex="{v}"/>')
        return out


def _f(v) -> str:
    return " ".join(f"{float(x):.8g}" for x in np.ravel(v))


def size_class_of(longest_extent: float) -> str:
    """``small`` (<= 1.25 hand), ``medium`` (<= 3 hands) or ``large``, from the longest extent in metres."""
    if longest_extent <= 1.25 * HAND_SIZE:
        return "small"
    if longest_extent <= 3.0 * HAND_SIZE:
        return "medium"
    return "large"


# ---------------------------------------------------------------------------- helpers
def _quat(R: np.ndarray) -> tuple[float, float, float, float]:
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return (float(w), float(x), float(y), float(z))


def _rz(a: float) -> np.ndarray:
    return Rotation.from_euler("z", a).as_matrix()


def _ry(a: float) -> np.ndarray:
    return Rotation.from_euler("y", a).as_matrix()


def _rx(a: float) -> np.ndarray:
    return Rotation.from_euler("x", a).as_matrix()


def _ring(n: int, radius: float, z: float, half: tuple[float, float, float], tilt: float = 0.0) -> list[Primitive]:
    """``n`` boxes around the z axis at ``radius``; each box's local x is radial, tilted up by ``tilt``."""
    out = []
    for k in range(n):
        a = 2 * np.pi * k / n
        R = _rz(a) @ _ry(-tilt)
        out.append(Primitive("box", half, (radius * np.cos(a), radius * np.sin(a), z), _quat(R)))
    return out


def _U(rng, lo, hi) -> float:
    return float(rng.uniform(lo, hi))


def _colour(rng, dark_prob: float = 0.1) -> tuple[float, float, float, float]:
    import colorsys

    v = _U(rng, 0.05, 0.14) if rng.random() < dark_prob else _U(rng, 0.45, 0.95)
    r, g, b = colorsys.hsv_to_rgb(_U(rng, 0, 1), _U(rng, 0.3, 0.9), v)
    return (r, g, b, 1.0)


# ---------------------------------------------------------------------------- classes
def _plate(rng, size):
    r = _U(rng, 0.05, 0.06) if size == "small" else _U(rng, 0.09, 0.14)
    t = 0.004
    parts = [Primitive("cylinder", (0.6 * r, t))]
    parts += _ring(16, 0.8 * r, t + np.sin(0.25) * 0.2 * r, (0.2 * r, np.pi * 0.8 * r / 16 + 0.003, t), tilt=0.25)
    return parts, ((0.08, 0.15) if size == "small" else (0.3, 0.6)), 0.5


def _bowl(rng, size):
    R = _U(rng, 0.05, 0.06) if size == "small" else _U(rng, 0.08, 0.12)
    H = _U(rng, 0.5, 0.7) * R
    rb, t = 0.5 * R, 0.004
    ang = np.arctan2(H, R - rb)
    half_len = 0.5 * np.hypot(H, R - rb)
    parts = [Primitive("cylinder", (rb, t))]
    parts += _ring(16, 0.5 * (R + rb), H / 2, (half_len, np.pi * R / 16 + 0.002, t), tilt=ang)
    return parts, ((0.1, 0.2) if size == "small" else (0.25, 0.45)), 0.5


def _block(rng, size):
    if size == "small":
        d = sorted([_U(rng, 0.03, 0.06), _U(rng, 0.04, 0.07), _U(rng, 0.06, 0.11)])
    else:
        d = sorted([_U(rng, 0.03, 0.06), _U(rng, 0.05, 0.09), _U(rng, 0.19, 0.3)])
    return [Primitive("box", (d[2] / 2, d[1] / 2, d[0] / 2))], ((0.05, 0.3) if size == "small" else (0.2, 0.6)), 0.6


def _ball(rng, size):
    return [Primitive("sphere", (_U(rng, 0.03, 0.04),))], (0.05, 0.15), 0.8


def _apple(rng, size):
    r = _U(rng, 0.033, 0.042)
    return (
        [
            Primitive("ellipsoid", (r, r, 0.9 * r)),
            Primitive("capsule", (0.003, 0.006), (0.0, 0.0, 0.9 * r + 0.006)),
        ],
        (0.12, 0.22),
        0.6,
    )


def _gamepad(rng, size):
    w = _U(rng, 0.045, 0.055)
    return (
        [
            Primitive("box", (w, 0.028, 0.013)),
            Primitive("capsule", (0.017, 0.022), (w * 0.9, -0.025, 0.0), _quat(_rx(np.pi / 2) @ _ry(0.3))),
            Primitive("capsule", (0.017, 0.022), (-w * 0.9, -0.025, 0.0), _quat(_rx(np.pi / 2) @ _ry(-0.3))),
        ],
        (0.15, 0.25),
        0.7,
    )


def _cd_container(rng, size):
    return [Primitive("box", (0.0625, 0.071, _U(rng, 0.008, 0.02)))], (0.05, 0.15), 0.4


def _helmet(rng, size):
    R, t = _U(rng, 0.1, 0.12), 0.006
    parts = []  # three latitudes of tiles tangent to the dome, and a cap
    for elev, n in ((0.2, 16), (0.6, 12), (1.0, 8)):
        for k in range(n):
            a = 2 * np.pi * k / n
            Rm = _rz(a) @ _ry(-elev)
            c = (R * np.cos(elev) * np.cos(a), R * np.cos(elev) * np.sin(a), R * np.sin(elev))
            parts.append(Primitive("box", (t, np.pi * R * np.cos(elev) / n + 0.004, 0.21 * R), c, _quat(Rm)))
    parts.append(Primitive("cylinder", (0.35 * R, t), (0, 0, R)))
    # a visor sticking out at the front, 3 cm above the table: the graspable part
    parts.append(Primitive("box", (0.035, 0.07, 0.005), (R + 0.02, 0, 0.03)))
    return parts, (0.3, 0.5), 0.6


def _ski_boot(rng, size):
    L = _U(rng, 0.14, 0.16)
    t = 0.008
    parts = [
        Primitive("box", (L, 0.05, 0.015), (0, 0, 0.015)),
        Primitive("box", (0.1, 0.045, 0.035), (0.03, 0, 0.065)),
    ]
    cx, cz, hx, hy, hz = -0.07, 0.2, 0.05, 0.045, 0.1
    parts += [
        Primitive("box", (t, hy, hz), (cx - hx, 0, cz)),
        Primitive("box", (t, hy, hz), (cx + hx, 0, cz)),
        Primitive("box", (hx, t, hz), (cx, -hy, cz)),
        Primitive("box", (hx, t, hz), (cx, hy, cz)),
    ]
    return parts, (0.8, 1.0), 0.7


def _plate_bundle(rng, size):
    r, n = _U(rng, 0.09, 0.12), int(rng.integers(3, 6))
    return [Primitive("cylinder", (r, 0.006), (0, 0, 0.013 * k)) for k in range(n)], (0.6, 1.0), 0.5


def _box(rng, size):
    d = [_U(rng, 0.19, 0.3), _U(rng, 0.05, 0.07), _U(rng, 0.1, 0.15)]
    return [Primitive("box", (d[0] / 2, d[1] / 2, d[2] / 2))], (0.2, 0.5), 0.6


def _robot_arm_link(rng, size):
    r, h = _U(rng, 0.022, 0.03), _U(rng, 0.07, 0.1)
    return (
        [
            Primitive("cylinder", (r, h), (0, 0, 0), _quat(_ry(np.pi / 2))),
            Primitive("box", (0.03, 0.04, 0.04), (h + 0.03, 0, 0)),
            Primitive("box", (0.03, 0.04, 0.04), (-h - 0.03, 0, 0)),
        ],
        (0.4, 0.8),
        0.5,
    )


def _cardboard_tube(rng, size):
    r, h, t, n = _U(rng, 0.025, 0.035), _U(rng, 0.2, 0.3), 0.004, 12
    parts = []
    for k in range(n):
        a = 2 * np.pi * k / n
        Rm = _rx(a)
        c = (0.0, -r * np.sin(a), r * np.cos(a))
        parts.append(Primitive("box", (h, np.pi * r / n + 0.002, t), c, _quat(Rm)))
    return parts, (0.08, 0.2), 0.6


def _foam(rng, size):
    return [Primitive("box", (_U(rng, 0.2, 0.25), _U(rng, 0.025, 0.035), _U(rng, 0.025, 0.04)))], (0.03, 0.1), 0.9


def _styrofoam(rng, size):
    return [Primitive("box", (_U(rng, 0.18, 0.23), _U(rng, 0.025, 0.035), _U(rng, 0.04, 0.06)))], (0.02, 0.05), 0.5


def _coil_of_wire(rng, size):
    R, r, n = _U(rng, 0.18, 0.23), _U(rng, 0.012, 0.018), 20
    half = np.pi * R / n
    parts = []
    for k in range(n):
        a = 2 * np.pi * (k + 0.5) / n
        parts.append(
            Primitive("capsule", (r, half), (R * np.cos(a), R * np.sin(a), 0.0), _quat(_rz(a) @ _rx(np.pi / 2)))
        )
    return parts, (0.5, 1.0), 0.6


def _mug(rng, size):
    r, h, t = _U(rng, 0.035, 0.045), _U(rng, 0.045, 0.055), 0.004
    parts = [Primitive("cylinder", (r, t), (0, 0, -h + t))]
    parts += _ring(12, r, 0.0, (t, np.pi * r / 12 + 0.002, h), 0)
    parts += [
        Primitive("box", (0.02, 0.006, 0.004), (r + 0.02, 0, 0.03)),
        Primitive("box", (0.02, 0.006, 0.004), (r + 0.02, 0, -0.03)),
        Primitive("box", (0.004, 0.006, 0.034), (r + 0.036, 0, 0)),
    ]
    return parts, (0.25, 0.4), 0.5


def _rock(rng, size):
    a = sorted([_U(rng, 0.025, 0.035), _U(rng, 0.03, 0.045), _U(rng, 0.035, 0.055)])
    return [Primitive("ellipsoid", (a[2], a[1], a[0]))], (0.2, 0.6), 0.7


def _dome_shell(R: float, H: float, t: float) -> list[Primitive]:
    """An elliptical cap of radius ``R`` and height ``H`` (m), hollow with a ``t`` m shell, its rim on z = 0, closed at
    the top by a flat disc of 0.4 of ``R``: the convex hulls of 5 bands x 16 sectors of the shell, and the disc."""
    top = np.arccos(0.4)  # the flat top has 0.4 of the rim's radius
    bands, sectors, overlap = 5, 16, np.radians(0.5)
    parts = []
    for i in range(bands):
        e0, e1 = top * i / bands, top * (i + 1) / bands
        for k in range(sectors):
            a0, a1 = 2 * np.pi * k / sectors - overlap, 2 * np.pi * (k + 1) / sectors + overlap
            pts = [
                ((R - d) * np.cos(e) * np.cos(a), (R - d) * np.cos(e) * np.sin(a), (H - d) * np.sin(e))
                for e in (e0, e1)
                for a in (a0, a1)
                for d in (0.0, t)
            ]
            parts.append(Primitive("mesh", (), vertices=np.array(pts)))
    parts.append(Primitive("cylinder", (0.4 * R, t / 2), (0, 0, H * np.sin(top) - t / 2)))
    return parts


def _upturned_bowl(rng, size):
    """A mixing bowl upside down: a dome (an elliptical cap, height 0.8-1.0 of its radius) closed at the top by
    the bowl's flat bottom. Each piece is the convex hull of one band-and-sector of the 4 mm shell."""
    R, t = _U(rng, 0.085, 0.12), 0.004
    H = _U(rng, 0.8, 1.0) * R
    return _dome_shell(R, H, t), (0.15, 0.45), 0.5


def _visored_dome(rng, size):
    """A dome with a peak: the shell of :func:`_upturned_bowl` (radius 9-12 cm, height 0.8-1.0 of it, 5 mm) and a flat
    peak 4-8 mm thick, 10-15 cm wide, sticking out 4-7 cm from its wall at 2-4.5 cm above the table, as a cap's or a
    sun hat's brim at the front: a dome whose footprint and sections the peak breaks."""
    R, t = _U(rng, 0.09, 0.12), 0.005
    H = _U(rng, 0.8, 1.0) * R
    out, half_w, z, thick = _U(rng, 0.04, 0.07), _U(rng, 0.05, 0.075), _U(rng, 0.02, 0.045), _U(rng, 0.004, 0.008)
    wall = R * np.cos(np.arcsin(min(z / H, 1.0)))  # the shell's radius at the peak's height
    inner = wall - 0.01  # the peak reaches 1 cm into the wall
    half_l = (wall + out - inner) / 2
    peak = Primitive("box", (half_l, half_w, thick / 2), (inner + half_l, 0.0, z))
    return [*_dome_shell(R, H, t), peak], (0.25, 0.5), 0.55


@dataclass(frozen=True)
class ClassInfo:
    generator: object
    sizes: tuple[str, ...]
    training: bool


CLASSES: dict[str, ClassInfo] = {
    "plate": ClassInfo(_plate, ("small", "medium"), True),
    "bowl": ClassInfo(_bowl, ("small", "medium"), True),
    "block": ClassInfo(_block, ("small", "medium"), True),
    "ball": ClassInfo(_ball, ("small",), False),
    "apple": ClassInfo(_apple, ("small",), False),
    "gamepad": ClassInfo(_gamepad, ("small",), False),
    "cd_container": ClassInfo(_cd_container, ("small",), False),
    "helmet": ClassInfo(_helmet, ("medium",), False),
    "ski_boot": ClassInfo(_ski_boot, ("medium",), False),
    "plate_bundle": ClassInfo(_plate_bundle, ("medium",), False),
    "box": ClassInfo(_box, ("medium",), False),
    "robot_arm_link": ClassInfo(_robot_arm_link, ("medium",), False),
    "cardboard_tube": ClassInfo(_cardboard_tube, ("large",), False),
    "foam": ClassInfo(_foam, ("large",), False),
    "styrofoam": ClassInfo(_styrofoam, ("large",), False),
    "coil_of_wire": ClassInfo(_coil_of_wire, ("large",), False),
    "mug": ClassInfo(_mug, ("small",), False),
    "rock": ClassInfo(_rock, ("small",), False),
    "upturned_bowl": ClassInfo(_upturned_bowl, ("medium",), False),
    "visored_dome": ClassInfo(_visored_dome, ("medium",), False),
}


def make_object(object_class: str, seed: int, size: str | None = None, name: str | None = None) -> ObjectSpec:
    """Generate an object of ``object_class`` from ``seed`` (same seed, same object).

    ``size`` picks one of the class's size classes (default: drawn from those the class allows).
    """
    if object_class not in CLASSES:
        raise ObjectError(f"unknown object class {object_class!r}; known: {', '.join(sorted(CLASSES))}")
    info = CLASSES[object_class]
    rng = np.random.default_rng([seed, sorted(CLASSES).index(object_class)])
    if size is None:
        size = info.sizes[int(rng.integers(len(info.sizes)))]
    if size not in info.sizes:
        raise ObjectError(f"class {object_class!r} comes in sizes {info.sizes}; got {size!r}")
    parts, mass_range, friction = info.generator(rng, size)
    return finish_object(
        name or f"{object_class}_{seed}",
        object_class,
        parts,
        mass=_U(rng, *mass_range),
        friction=friction,
        rgba=_colour(rng),
    )


def finish_object(name, object_class, parts, density=None, mass=None, friction=0.6, rgba=(0.7, 0.7, 0.7, 1.0)):
    """Centre the parts on their bounding box, compute mass (from density unless given), extents, size class."""
    pts = np.vstack([p.object_points() for p in parts])
    centre = (pts.min(0) + pts.max(0)) / 2
    moved = tuple(
        Primitive(p.kind, p.size, tuple(np.array(p.pos) - centre), p.quat, p.vertices)
        if p.kind != "mesh"
        else Primitive(p.kind, p.size, p.pos, p.quat, np.asarray(p.vertices) - centre)
        for p in parts
    )
    extents = tuple(float(e) for e in pts.max(0) - pts.min(0))
    if mass is None:
        mass = float(np.clip(density * sum(p.volume() for p in moved), 0.02, 1.0))
    return ObjectSpec(
        name, object_class, size_class_of(max(extents)), moved, float(mass), float(friction), tuple(rgba), extents
    )
