"""Collision and distance of a robot against scene obstacles, a point cloud, and itself (coal).

Obstacles live in the world frame. A point cloud becomes a coal octree whose leaves are cubes of side
``resolution`` (metres): collision against it is exact up to one voxel. Every robot geometry can carry a
margin (metres): it collides when closer than its margin. Finger geometry (the bodies listed in the hand
metadata's ``finger_bodies``) can be left out, since fingers are meant to touch the object.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from kinematics._checks import as_finite_array, as_transform
from kinematics.errors import InputError
from kinematics.robot import Robot

__all__ = ["CollisionChecker", "CollisionReport"]


@dataclass(frozen=True)
class CollisionReport:
    """Outcome of one check: colliding ``(robot_geometry, other)`` pairs and optionally the minimum distance.

    ``min_distance`` (metres) is over the pairs checked, negative when penetrating, None unless requested.
    Against a point cloud it is accurate to about one octree voxel.
    """

    in_collision: bool
    pairs: list[tuple[str, str]] = field(default_factory=list)
    min_distance: float | None = None
    closest_pair: tuple[str, str] | None = None


@dataclass
class _Obstacle:
    name: str
    geometry: coal.CollisionGeometry
    transform_obstacle_to_world: np.ndarray


class CollisionChecker:
    """Checks a :class:`Robot` at configurations theta against obstacles and itself.

    The robot geometry and the obstacles form one Pinocchio ``GeometryModel`` (obstacles fixed to the
    robot's base frame), so a check is one ``pinocchio.computeCollisions`` call in C++ over the pairs
    (robot geometry x obstacle).

    Args:
        robot: the robot; its ``transform_base_to_world`` places it in the world (re-read at every check).
        margin: default margin of every robot geometry, in metres (collision when closer than it).
        link_margins: per-body margins in metres, ``{body_name: margin}``, overriding ``margin``.
        include_fingers: False leaves the finger geometry out of obstacle checks (not of self checks).
        include_base: False (default) leaves out geometry fixed to the robot's base (it cannot move, and a
            base standing on the table would always collide with it).
    """

    def __init__(
        self,
        robot: Robot,
        margin: float = 0.0,
        link_margins: dict[str, float] | None = None,
        include_fingers: bool = True,
        include_base: bool = False,
    ):
        if not np.isfinite(margin) or margin < 0:
            raise InputError(f"margin must be a finite distance >= 0 in metres; got {margin}")
        self.robot = robot
        self._obstacles: dict[str, _Obstacle] = {}
        link_margins = dict(link_margins or {})
        unknown = set(link_margins) - set(robot.geometry_bodies)
        if unknown:
            raise InputError(
                f"link_margins names bodies without collision geometry: {sorted(unknown)} "
                f"(bodies with geometry: {sorted(set(robot.geometry_bodies))})"
            )
        self.margins = np.array([link_margins.get(b, margin) for b in robot.geometry_bodies], dtype=float)
        gobj = robot.geom_model.geometryObjects
        self.active_geometry = [
            i
            for i in range(len(gobj))
            if (include_fingers or not robot.finger_geometry[i]) and (include_base or gobj[i].parentJoint != 0)
        ]
        self.self_pairs = self._self_collision_pairs()
        self._self_gm = robot.geom_model.copy()
        for i, j in self.self_pairs:
            self._self_gm.addCollisionPair(pin.CollisionPair(i, j))
        self._self_gd = self._make_data(self._self_gm, [self.margins[i] for i, _ in self.self_pairs])
        self._gm = None
        self._gd = None
        self._pairs: list[tuple[int, str]] = []
        self._base_used: np.ndarray | None = None

    # ------------------------------------------------------------------ obstacles
    @property
    def obstacle_names(self) -> list[str]:
        return list(self._obstacles)

    def _add(self, name: str, geometry: coal.CollisionGeometry, transform) -> None:
        T = as_transform(transform, f"transform of obstacle {name!r}")
        self._obstacles[name] = _Obstacle(name, geometry, T)
        self._gm = None

    def add_box(self, name: str, half_extents, transform_box_to_world) -> None:
        """A box of ``half_extents`` (m) centred at the origin of its frame."""
        h = as_finite_array(half_extents, "half_extents", (3,))
        if np.any(h <= 0):
            raise InputError(f"half_extents of box {name!r} must be positive (metres); got {h.tolist()}")
        self._add(name, coal.Box(*(2 * h)), transform_box_to_world)

    def add_sphere(self, name: str, radius: float, transform_sphere_to_world) -> None:
        r = float(radius)
        if not r > 0:
            raise InputError(f"radius of sphere {name!r} must be positive (metres); got {radius}")
        self._add(name, coal.Sphere(r), transform_sphere_to_world)

    def add_convex(self, name: str, vertices, transform_object_to_world) -> None:
        """The convex hull of ``vertices`` ``(N, 3)`` (m, in the object frame)."""
        v = as_finite_array(vertices, "vertices", (None, 3))
        if len(v) < 4:
            raise InputError(f"vertices of convex {name!r} needs at least 4 points; got {len(v)}")
        pts = coal.StdVec_Vec3s()
        for p in v:
            pts.append(p)
        self._add(name, coal.Convex.convexHull(pts, False, None), transform_object_to_world)

    def add_point_cloud(self, name: str, points_world, resolution: float = 0.01) -> None:
        """A point cloud ``(N, 3)`` in the world frame (m), as an octree of voxel side ``resolution`` (m)."""
        pts = as_finite_array(points_world, "points_world", (None, 3))
        if len(pts) == 0:
            raise InputError(f"points_world of point cloud {name!r} is empty")
        if not (np.isfinite(resolution) and resolution > 0):
            raise InputError(f"resolution must be a positive voxel size in metres; got {resolution}")
        self._add(name, coal.makeOctree(pts, float(resolution)), np.eye(4))

    def add_obstacles_from(self, other: CollisionChecker) -> None:
        """Every obstacle of ``other`` (the same coal geometry, not a copy: an octree is built once)."""
        self._obstacles.update(other._obstacles)
        self._gm = None

    def remove(self, name: str) -> None:
        if name not in self._obstacles:
            raise InputError(f"no obstacle named {name!r}; obstacles: {self.obstacle_names}")
        del self._obstacles[name]
        self._gm = None

    # ------------------------------------------------------------------ internals
    @staticmethod
    def _make_data(gm: pin.GeometryModel, margins) -> pin.GeometryData:
        gd = pin.GeometryData(gm)
        for req, m in zip(gd.collisionRequests, margins, strict=True):
            req.security_margin = float(m)
        return gd

    def _obstacle_model(self) -> tuple[pin.GeometryModel, pin.GeometryData]:
        base = self.robot.transform_base_to_world
        if self._gm is not None and np.array_equal(base, self._base_used):
            return self._gm, self._gd
        gm = self.robot.geom_model.copy()
        inv_base = np.linalg.inv(base)
        pairs: list[tuple[int, str]] = []
        for obs in self._obstacles.values():
            placement = pin.SE3(inv_base @ obs.transform_obstacle_to_world)
            gid = gm.addGeometryObject(pin.GeometryObject(f"obstacle/{obs.name}", 0, 0, placement, obs.geometry))
            for i in self.active_geometry:
                gm.addCollisionPair(pin.CollisionPair(i, gid))
                pairs.append((i, obs.name))
        self._gm, self._pairs, self._base_used = gm, pairs, base.copy()
        self._gd = self._make_data(gm, [self.margins[i] for i, _ in pairs])
        return self._gm, self._gd

    def _run(self, gm, gd, theta, compute_distance: bool, stop_at_first: bool, names) -> CollisionReport:
        r = self.robot
        q = r.expand(theta)
        hit = pin.computeCollisions(r.model, r.data, gm, gd, q, stop_at_first)
        pairs = []
        if hit:
            pairs = [names[k] for k, res in enumerate(gd.collisionResults) if res.isCollision()]
        if not compute_distance:
            return CollisionReport(bool(hit), pairs)
        if not names:
            return CollisionReport(False, [], float("inf"), None)
        pin.computeDistances(gm, gd)  # placements are current: computeCollisions updated them
        d = np.array([res.min_distance for res in gd.distanceResults])
        k = int(np.argmin(d))
        return CollisionReport(bool(hit), pairs, float(d[k]), names[k])

    # ------------------------------------------------------------------ queries
    def check(self, theta, compute_distance: bool = False, stop_at_first: bool = False) -> CollisionReport:
        """Robot at ``theta`` against every obstacle.

        With ``compute_distance`` the minimum signed distance over all (active geometry, obstacle) pairs is
        computed too (slower: a distance query per pair, costly against a large octree).
        """
        gm, gd = self._obstacle_model()
        names = self.robot.geometry_names
        return self._run(gm, gd, theta, compute_distance, stop_at_first, [(names[i], o) for i, o in self._pairs])

    def check_self(self, theta, compute_distance: bool = False) -> CollisionReport:
        """Self-collision of the robot at ``theta`` over :attr:`self_pairs` (adjacent links filtered)."""
        names = self.robot.geometry_names
        return self._run(
            self._self_gm,
            self._self_gd,
            theta,
            compute_distance,
            False,
            [(names[i], names[j]) for i, j in self.self_pairs],
        )

    def _self_collision_pairs(self) -> list[tuple[int, int]]:
        """Geometry pairs worth testing: not on the same or adjacent joints, not excluded in the MJCF."""
        r = self.robot
        gobj = r.geom_model.geometryObjects
        excluded = set()
        root = ET.parse(r.model_path).getroot()
        for ex in root.iterfind("./contact/exclude"):
            excluded.add(frozenset((ex.get("body1"), ex.get("body2"))))
        parents = r.model.parents
        pairs = []
        for i in range(len(gobj)):
            for j in range(i + 1, len(gobj)):
                ji, jj = gobj[i].parentJoint, gobj[j].parentJoint
                if ji == jj or parents[ji] == jj or parents[jj] == ji:
                    continue
                if frozenset((r.geometry_bodies[i], r.geometry_bodies[j])) in excluded:
                    continue
                pairs.append((i, j))
        return pairs
