"""What the refinement's contact constraints see: the fingers' contact spheres and the target's surface (world
frame, metres).

- :func:`contact_spheres`: for each fingertip, spheres covering the collision geometries of the link that carries
  it (the BarrettHand's distal capsules, the Katana's finger shank, knee and pad): a capsule's or cylinder's axis
  with its radius, a box's largest face as a grid of spheres of its least half side, a sphere itself. Their
  distance to the surface at the finger's closure is the contact distance.
- :class:`ContactSurface`: the target's observed points completed with their mirror image about the vertical
  plane through the target's top facing the camera (:func:`grasp_opt.methods.geometric.mirror_about_top`; a
  sensor sees the near half of an object), one point per ``voxel``; the points a solve uses get an outward unit
  normal (the least-variance direction of their neighbours within ``normal_radius``, turned away from the
  centroid of the completed points within ``orient_radius``: outward on a solid, but on a thin wall (a bowl's,
  a plate's) the side away from the object's middle).
- :func:`seed_closure`: where each closing dof of a seed first brings its finger's spheres onto the surface,
  as a fraction of the way from the pre-shape to the ``closed`` value (the kinematic closure on the points, in
  ``steps`` steps; 1 where the finger closes fully without touching).
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
from scipy.spatial import cKDTree

from grasp_opt.methods.geometric import mirror_about_top
from grasp_opt.perception.cloud import SUPPORT_BAND_M, voxel_downsample

__all__ = [
    "ContactSphere",
    "ContactSurface",
    "closing_rows",
    "contact_set",
    "contact_spheres",
    "seed_closure",
    "sphere_centres_numeric",
]


@dataclass(frozen=True)
class ContactSphere:
    """A sphere on collision geometry ``geometry`` (index in the robot's geometry model) of fingertip
    ``finger`` (index in the metadata's fingertip frames): centre ``offset`` (3,) in the geometry's frame,
    ``radius`` (m)."""

    finger: int
    geometry: int
    offset: tuple[float, float, float]
    radius: float


BOX_SPACING_M = 0.008  # the least spacing of a box face's spheres (a thin pad's would be 5 mm apart otherwise)


def _sphere_chain(s, spacing_factor: float = 1.0) -> list[tuple[np.ndarray, float]]:
    """Spheres ``(offset, radius)`` covering one coal shape in its own frame (an empty list for other shapes):
    along a capsule's or cylinder's axis every ``spacing_factor`` radii, on a box's largest face every
    ``max(2 r, BOX_SPACING_M)``."""
    if isinstance(s, coal.Sphere):
        return [(np.zeros(3), float(s.radius))]
    if isinstance(s, coal.Capsule | coal.Cylinder):
        half, r = float(s.halfLength), float(s.radius)
        n = max(2, int(np.ceil(2 * half / (spacing_factor * r))) + 1)
        return [(np.array([0.0, 0.0, z]), r) for z in np.linspace(-half, half, n)]
    if isinstance(s, coal.Box):
        hs = np.asarray(s.halfSide, dtype=float)
        thin = int(np.argmin(hs))
        r = float(hs[thin])
        a, b = [i for i in range(3) if i != thin]
        gap = max(2.0 * r, BOX_SPACING_M)
        na = max(2, int(np.ceil(2 * max(hs[a] - r, 0.0) / gap)) + 1)
        nb = max(2, int(np.ceil(2 * max(hs[b] - r, 0.0) / gap)) + 1)
        out = []
        for u in np.linspace(-max(hs[a] - r, 0.0), max(hs[a] - r, 0.0), na):
            for v in np.linspace(-max(hs[b] - r, 0.0), max(hs[b] - r, 0.0), nb):
                off = np.zeros(3)
                off[a], off[b] = u, v
                out.append((off, r))
        return out
    return []


def contact_spheres(robot) -> list[ContactSphere]:
    """The spheres of every fingertip's link (see the module docstring), fingertip by fingertip."""
    meta = robot.metadata
    out = []
    for k, frame in enumerate(meta.fingertip_frames):
        joint = robot.model.frames[robot.frame_id(frame)].parentJoint
        for g, obj in enumerate(robot.geom_model.geometryObjects):
            if obj.parentJoint != joint or not robot.finger_geometry[g]:
                continue
            for off, r in _sphere_chain(obj.geometry):
                out.append(ContactSphere(k, g, tuple(map(float, off)), r))
    return out


@dataclass
class ContactSurface:
    """The completed target surface: ``points`` ``(N, 3)`` (world) with their KD-tree; the outward unit normals
    of the points a solve uses are computed on first use (:meth:`normals_at`) and kept."""

    points: np.ndarray
    tree: cKDTree
    normal_radius: float = 0.015
    orient_radius: float = 0.1
    _normals: np.ndarray | None = None

    @classmethod
    def from_target(
        cls,
        target: np.ndarray,
        camera_position: np.ndarray,
        support_z: float | None,
        voxel: float = 0.005,
        normal_radius: float = 0.015,
        orient_radius: float = 0.1,
        mirror: bool = True,
    ) -> ContactSurface | None:
        """The surface of the ``target`` points (world, above the support band), completed by the mirror (see the
        module docstring); None where fewer than 10 points are above the support."""
        pts = np.asarray(target, dtype=np.float64).reshape(-1, 3)
        if support_z is not None:
            pts = pts[pts[:, 2] > support_z + SUPPORT_BAND_M]
        if len(pts) < 10:
            return None
        if mirror:
            pts = mirror_about_top(pts, camera_position)
        pts = voxel_downsample(pts, voxel)
        return cls(pts, cKDTree(pts), normal_radius, orient_radius)

    def normals_at(self, idx: np.ndarray) -> np.ndarray:
        """Outward unit normals ``(len(idx), 3)`` of the points ``idx``: the least-variance direction of the
        points within ``normal_radius``, turned away from the centroid of those within ``orient_radius`` (that
        direction itself where fewer than 3 neighbours are near)."""
        if self._normals is None:
            self._normals = np.full_like(self.points, np.nan)
        idx = np.asarray(idx, dtype=int)
        for i in np.unique(idx[np.isnan(self._normals[idx, 0])]):
            p = self.points[i]
            q = self.points[self.tree.query_ball_point(p, self.normal_radius)]
            out = p - self.points[self.tree.query_ball_point(p, self.orient_radius)].mean(0)
            n = out
            if len(q) >= 3:
                v = np.linalg.eigh(np.cov((q - q.mean(0)).T))[1][:, 0]
                n = v if v @ out >= 0.0 else -v
            self._normals[i] = n / max(float(np.linalg.norm(n)), 1e-12)
        return self._normals[idx]


def closing_rows(robot, theta: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """``theta`` with each closing hand dof moved ``fractions`` (one per closing dof, 0-1) of the way from its
    value to its ``closed`` value."""
    meta = robot.metadata
    out = np.array(theta, dtype=np.float64)
    j = 0
    for i, d in enumerate(meta.hand_dofs):
        if d.closing:
            k = robot.n_arm + i
            out[k] = out[k] + fractions[j] * (d.closed - out[k])
            j += 1
    return out


def sphere_centres_numeric(robot, spheres: list[ContactSphere], theta: np.ndarray) -> np.ndarray:
    """The contact spheres' centres ``(S, 3)`` (world) at ``theta``."""
    poses = robot.geometry_poses(theta)
    return np.array([poses[sp.geometry][:3, :3] @ sp.offset + poses[sp.geometry][:3, 3] for sp in spheres])


def seed_closure(
    robot,
    spheres: list[ContactSphere],
    surface: ContactSurface,
    theta: np.ndarray,
    steps: int = 25,
    bisections: int = 5,
) -> np.ndarray:
    """The closure fraction of each closing dof at a seed (see the module docstring): the first of ``steps``
    fractions in (0, 1] at which a sphere of a finger that dof moves reaches the surface points, narrowed by
    ``bisections`` halvings of the step before it."""
    meta = robot.metadata
    closing = [i for i, d in enumerate(meta.hand_dofs) if d.closing]
    radii = np.array([sp.radius for sp in spheres])
    finger = np.array([sp.finger for sp in spheres])
    out = np.ones(len(closing))
    grid = np.linspace(0.0, 1.0, steps)
    for j, i in enumerate(closing):
        moved = _fingers_moved_by(robot, theta, robot.n_arm + i)
        mask = np.isin(finger, moved)
        if not mask.any():
            continue

        def touches(f: float, j: int = j, mask: np.ndarray = mask) -> bool:
            frac = np.zeros(len(closing))
            frac[j] = f
            c = sphere_centres_numeric(robot, spheres, closing_rows(robot, theta, frac))[mask]
            d, _ = surface.tree.query(c)
            return bool(np.any(d - radii[mask] <= 0.0))

        for a, b in zip(grid[:-1], grid[1:], strict=True):
            if touches(b):
                for _ in range(bisections):
                    mid = 0.5 * (a + b)
                    a, b = (a, mid) if touches(mid) else (mid, b)
                out[j] = b
                break
    return out


def _fingers_moved_by(robot, theta: np.ndarray, k: int, delta: float = 1e-3) -> list[int]:
    """The fingertips whose positions change when theta's entry ``k`` moves by ``delta``."""
    a = robot.fingertip_positions(theta)
    th = np.array(theta, dtype=np.float64)
    th[k] += delta
    b = robot.fingertip_positions(th)
    return [int(i) for i in np.flatnonzero(np.linalg.norm(b - a, axis=1) > 1e-7)]


def contact_set(
    surface: ContactSurface, centres: np.ndarray, n: int, per_sphere: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ``per_sphere`` surface points nearest each contact-sphere centre ``(S, 3)`` (at most ``n`` in all, the
    nearest first), padded to ``n`` rows 10 m above the first centre: points ``(n, 3)``, normals ``(n, 3)`` and
    mask ``(n,)``."""
    d, i = surface.tree.query(centres, k=min(per_sphere, len(surface.points)))
    d, i = np.asarray(d).ravel(), np.asarray(i).ravel()
    order = np.argsort(d, kind="stable")
    _, first = np.unique(i[order], return_index=True)
    chosen = i[order][np.sort(first)][:n]
    pts = np.tile(centres[0] + [0.0, 0.0, 10.0], (n, 1))
    nrm = np.tile([0.0, 0.0, 1.0], (n, 1))
    mask = np.zeros(n)
    pts[: len(chosen)], nrm[: len(chosen)] = surface.points[chosen], surface.normals_at(chosen)
    mask[: len(chosen)] = 1.0
    return pts, nrm, mask
