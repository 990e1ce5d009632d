"""Surface samples of shapes (their own frame, m): spheres, boxes, cylinders, capsules, convex hulls and the
coal collision geometries of a robot model. The grasp rule of :mod:`grasp_opt.methods.section_grasps` and the
harness's ground truth (:mod:`sim.ideal_grasps`) sample hands and objects with them."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from kinematics.errors import InputError

__all__ = [
    "box_surface_points",
    "cylinder_surface_points",
    "geometry_surface_points",
    "hull_surface_points",
    "sphere_points",
]


def sphere_points(n: int) -> np.ndarray:
    """``n`` points evenly spread on the unit sphere (a Fibonacci lattice), ``(n, 3)``."""
    k = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * k / n)
    th = np.pi * (1 + 5**0.5) * k
    return np.c_[np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)]


def _grid(a: float, b: float, step: float) -> np.ndarray:
    n = max(2, int(np.ceil((b - a) / step)) + 1)
    return np.linspace(a, b, n)


def box_surface_points(h, step: float) -> np.ndarray:
    """The six faces of a box of half extents ``h``, sampled on a grid about ``step`` apart."""
    h = np.asarray(h, float)
    out = []
    for ax in range(3):
        u, v = [i for i in range(3) if i != ax]
        U, V = np.meshgrid(_grid(-h[u], h[u], step), _grid(-h[v], h[v], step), indexing="ij")
        for s in (-1.0, 1.0):
            p = np.zeros((U.size, 3))
            p[:, u], p[:, v], p[:, ax] = U.ravel(), V.ravel(), s * h[ax]
            out.append(p)
    return np.vstack(out)


def cylinder_surface_points(r: float, half: float, step: float, caps: str = "flat") -> np.ndarray:
    """A cylinder of radius ``r`` and half length ``half`` along z; ``caps="round"``: a capsule."""
    n = max(8, int(np.ceil(2 * np.pi * r / step)))
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    Z = _grid(-half, half, step)
    side = np.array([(r * np.cos(t), r * np.sin(t), z) for z in Z for t in a])
    if caps == "round":
        s = sphere_points(max(12, int(4 * np.pi * r * r / step**2))) * r
        cap = np.vstack([s[s[:, 2] >= 0] + [0, 0, half], s[s[:, 2] < 0] - [0, 0, half]])
    else:
        rings = [(rr * np.cos(t), rr * np.sin(t)) for rr in _grid(0, r, step)[1:] for t in a] + [(0.0, 0.0)]
        rings = np.array(rings)
        cap = np.vstack([np.c_[rings, np.full(len(rings), z)] for z in (-half, half)])
    return np.vstack([side, cap])


def hull_surface_points(vertices: np.ndarray, step: float) -> np.ndarray:
    """The convex hull of ``vertices``: its vertices and its faces sampled about ``step`` apart."""
    hull = ConvexHull(vertices)
    out = [vertices]
    for simplex in hull.simplices:
        a, b, c = vertices[simplex]
        n = max(1, int(np.ceil(max(np.linalg.norm(b - a), np.linalg.norm(c - a)) / step)))
        for i in range(n + 1):
            for j in range(n + 1 - i):
                out.append((a + (b - a) * i / n + (c - a) * j / n)[None])
    return np.vstack(out)


def geometry_surface_points(geometry, step: float) -> np.ndarray:
    """A coal collision geometry (capsule, cylinder, box, sphere, ellipsoid, convex) in its own frame."""
    import coal

    if isinstance(geometry, coal.Capsule):
        return cylinder_surface_points(geometry.radius, geometry.halfLength, step, caps="round")
    if isinstance(geometry, coal.Cylinder):
        return cylinder_surface_points(geometry.radius, geometry.halfLength, step)
    if isinstance(geometry, coal.Box):
        return box_surface_points(np.asarray(geometry.halfSide), step)
    if isinstance(geometry, coal.Sphere):
        return sphere_points(max(20, int(4 * np.pi * geometry.radius**2 / step**2))) * geometry.radius
    if isinstance(geometry, coal.Ellipsoid):
        return sphere_points(400) * np.asarray(geometry.radii)
    if isinstance(geometry, coal.ConvexBase):
        return np.array(geometry.points())
    raise InputError(
        f"collision geometry {type(geometry).__name__} cannot be sampled; use capsules, boxes, "
        "cylinders, spheres, ellipsoids or convex meshes"
    )
