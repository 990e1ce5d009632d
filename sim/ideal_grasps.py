"""Best-case grasps from ground truth: the harness's calibration grasps (never for the planner).

The rule uses only the true geometry of the target (its ``spec.parts`` at ``transform_object_to_world``),
the table top (the plane z = 0 of the world) and the robot's hand metadata and kinematics, never a class
name, so it applies unchanged to a user mesh:

1. **Object.** The parts are sampled into surface points (3 mm apart, world frame); the centre of mass
   is the volume-weighted centroid of the parts (uniform density, as the simulator's objects have).
2. **Hand, sections, checks and choice**: :func:`grasp_opt.section_grasps` on those points (the same
   rule the planner's ``geometric`` method runs on the observed target; its module docstring gives the
   search and the score). The fingers' grip force is the drive's stall force (``drive.primary_stall`` of
   hand.json, or the actuator's force limit) over the fingertip's closing displacement per unit of the dof.
3. **Arm.** The best candidates in turn get inverse kinematics (:func:`kinematics.solve_ik`) for the grasp
   and the pre-grasp, an arm check against the table and the object (:class:`kinematics.CollisionChecker`,
   the object's parts as convex hulls) at both, and a collision-checked joint path from home (home -> 25 cm
   above the pre-grasp -> pre-grasp, or home -> pre-grasp when that line is free). The first that passes is
   the grasp.

:func:`hand_capacity` reports the hand's maximal opening and grip force; :func:`object_limits` the
object's minimal horizontal width and weight against that grip (``mass * g`` vs ``friction * total grip
force``), the physical reasons a class may be out of the hand's reach.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.spatial.transform import Rotation

from grasp_opt import PointObject, WallGraspConfig, by_direction, least_width, section_grasps, wall_grasps
from kinematics import PREGRASP_TOLERANCE, CollisionChecker, Robot, grasp_poses, hand_table, solve_ik
from kinematics.surface_samples import (
    box_surface_points,
    cylinder_surface_points,
    hull_surface_points,
    sphere_points,
)
from sim.errors import SimError
from sim.objects import ObjectSpec, Primitive
from sim.scene import Scene

__all__ = [
    "HandCapacity",
    "IdealGrasp",
    "ObjectLimits",
    "hand_capacity",
    "ideal_grasp",
    "ideal_grasps",
    "object_limits",
    "object_surface",
]

GRAVITY = 9.81  # m/s^2
OBJECT_SPACING = 0.003  # m between object surface samples


# ---------------------------------------------------------------------------- surface samples
def primitive_points(p: Primitive, step: float = OBJECT_SPACING) -> np.ndarray:
    """Surface samples of one object piece in the object frame (m), about ``step`` apart."""
    s = p.size
    if p.kind == "box":
        local = box_surface_points(s, step)
    elif p.kind == "sphere":
        local = sphere_points(max(20, int(4 * np.pi * s[0] ** 2 / step**2))) * s[0]
    elif p.kind == "ellipsoid":
        area = 4 * np.pi * ((s[0] * s[1]) ** 1.6 / 3 + (s[0] * s[2]) ** 1.6 / 3 + (s[1] * s[2]) ** 1.6 / 3) ** (1 / 1.6)
        local = sphere_points(max(20, int(area / step**2))) * np.asarray(s)
    elif p.kind == "capsule":
        local = cylinder_surface_points(s[0], s[1], step, caps="round")
    elif p.kind == "cylinder":
        local = cylinder_surface_points(s[0], s[1], step)
    elif p.kind == "mesh":
        return hull_surface_points(np.asarray(p.vertices, float), step) @ _rot(p.quat).T + np.asarray(p.pos)
    else:
        raise SimError(
            f"primitive kind {p.kind!r} cannot be sampled (known: box, sphere, ellipsoid, capsule, cylinder, mesh)"
        )
    return local @ _rot(p.quat).T + np.asarray(p.pos)


def _rot(quat_wxyz) -> np.ndarray:
    w, x, y, z = quat_wxyz
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def _part_centroid(p: Primitive) -> np.ndarray:
    if p.kind == "mesh":
        v = np.asarray(p.vertices, float)
        return v.mean(0) @ _rot(p.quat).T + np.asarray(p.pos)
    return np.asarray(p.pos, float)


@dataclass(frozen=True)
class _ObjectGeometry:
    points: PointObject  # surface samples (world) and the centre of mass
    hulls_object: list[np.ndarray]  # per part: points bounding it, object frame (for the arm's collision checker)


def _object_geometry(spec: ObjectSpec, T: np.ndarray) -> _ObjectGeometry:
    pts = np.vstack([primitive_points(p) for p in spec.parts])
    world = pts @ T[:3, :3].T + T[:3, 3]
    vols = np.array([p.volume() for p in spec.parts])
    com = (np.array([_part_centroid(p) for p in spec.parts]) * vols[:, None]).sum(0) / vols.sum()
    hulls = [primitive_points(p, 0.01) for p in spec.parts]
    return _ObjectGeometry(PointObject.from_points(world, T[:3, :3] @ com + T[:3, 3]), hulls)


def object_surface(scene: Scene, index: int | None = None) -> PointObject:
    """The true surface of the scene's object ``index`` (default: the target) at its settled pose: samples about
    3 mm apart (world, m) and its centre of mass (each piece's centroid weighted by its volume). Ground truth: for
    the harness and the benchmarks, never the planner."""
    obj = scene.objects[scene.target if index is None else index]
    return _object_geometry(obj.spec, obj.transform_object_to_world).points


# ---------------------------------------------------------------------------- the hand
@dataclass(frozen=True)
class HandCapacity:
    """What the hand can hold, from its metadata, kinematics and actuator limits (hand frame, m, N).

    ``max_opening``: the largest clear gap between the fingertip pads of the +y and -y finger groups, with
    the tips at least 2 cm ahead of the palm face (:func:`kinematics.hand_table`). ``grip_force_per_dof``:
    the force each closing dof's fingers can press with at their tips (the drive's stall force, or the
    actuator's force limit, over the fingertip's closing displacement per unit of the dof, at mid-stroke;
    summed over the tips it moves). ``total_grip_force``: their sum, the normal force the fingers can press
    with altogether.
    """

    robot: str
    max_opening: float
    fingertip_radius: float
    grip_force_per_dof: dict[str, float]
    total_grip_force: float

    @property
    def total_grip_force_n(self) -> float:
        return self.total_grip_force


@lru_cache(maxsize=8)
def _hand_capacity_cached(folder: str) -> HandCapacity:
    robot = Robot(folder)
    table = hand_table(robot)
    closing_dofs = [k for k, d in enumerate(robot.metadata.hand_dofs) if d.closing]
    grip = _grip_forces(robot, closing_dofs, table.values)
    return HandCapacity(robot.name, table.max_opening, table.fingertip_radius, grip, float(sum(grip.values())))


def hand_capacity(robot: Robot) -> HandCapacity:
    """The hand's :class:`HandCapacity` (cached per robot folder; the base placement does not matter)."""
    return _hand_capacity_cached(str(robot.folder))


def _grip_forces(robot: Robot, closing_dofs, values: np.ndarray) -> dict[str, float]:
    """Force at the fingertips per closing dof (N): the drive's stall force (hand.json ``drive.primary_stall``; else
    the actuator's force limit times its gear) over the sum of
    the closing-axis displacements of the fingertips that dof moves, per unit of the dof, at mid-stroke."""
    import mujoco

    meta = robot.metadata
    n_arm = robot.n_arm
    model = mujoco.MjModel.from_xml_path(str(robot.model_path))
    mid = values[len(values) // 2]

    def tips(v):
        th = robot.theta_home.copy()
        th[n_arm:] = v
        T_inv = np.linalg.inv(robot.hand_pose(th))
        return robot.fingertip_positions(th) @ T_inv[:3, :3].T + T_inv[:3, 3]

    out = {}
    for k in closing_dofs:
        d = meta.hand_dofs[k]
        if meta.drive is not None:  # the finger drive stops the driven joint at this force (sim.finger_drive)
            limit = float(meta.drive.primary_stall)
        else:
            a = model.actuator(d.actuator)
            limit = float(abs(a.forcerange[1])) if model.actuator_forcelimited[a.id] else float("inf")
            limit *= float(abs(a.gear[0]))
        dv = 1e-4 * (d.closed - d.open)
        v0, v1 = mid.copy(), mid.copy()
        v1[k] += dv
        speed = np.linalg.norm(tips(v1) - tips(v0), axis=1) / abs(dv)  # m per unit of the dof, per fingertip
        moved = speed > 1e-6
        # the actuator's work spreads over the fingertips it moves: each presses with limit / sum of speeds
        per_tip = limit / float(speed[moved].sum()) if moved.any() else 0.0
        out[d.name] = per_tip * int(moved.sum())
    return out


# ---------------------------------------------------------------------------- object limits
@dataclass(frozen=True)
class ObjectLimits:
    """Why a hand may be unable to take an object: width and weight against its capacity (m, N)."""

    min_width: float  # least horizontal caliper width of the object
    max_opening: float
    weight: float  # mass * g
    friction_grip: float  # friction * total grip force
    too_wide: bool
    too_heavy: bool


def object_limits(scene: Scene, index: int | None = None) -> ObjectLimits:
    """Measured width and weight of object ``index`` (default: the target) against the scene robot's hand."""
    i = scene.target if index is None else index
    obj = scene.objects[i]
    geo = _object_geometry(obj.spec, obj.transform_object_to_world)
    cap = hand_capacity(scene.robot)
    w = least_width(geo.points.points_world)
    weight = obj.spec.mass * GRAVITY
    grip = obj.spec.friction * cap.total_grip_force
    return ObjectLimits(w, cap.max_opening, weight, grip, w > cap.max_opening, weight > grip)


# ---------------------------------------------------------------------------- the grasp
@dataclass
class IdealGrasp:
    """A best-case grasp of the target (world frame, m, rad). ``plan()`` gives the executable GraspPlan."""

    theta: np.ndarray  # grasp configuration (arm + the hand's pre-shape)
    theta_pregrasp: np.ndarray
    path: np.ndarray  # (K, n_arm) from home to the pre-grasp
    transform_hand_to_world: np.ndarray
    kind: str  # "enclose" (across the whole section) or "edge" (one interval of it: a rim, an edge)
    width: float  # m, the gripped section's width along the closing axis
    contact_height: float  # m above the table, middle of the contacts
    torque_arm: float  # m, horizontal distance from the centre of mass to the middle of the contacts
    preshape: str  # "open" or "fitted", prefixed "tripod " for the tripod's spread
    antipodal_excess: float = 0.0  # rad, summed over the contacts, by which the squeeze leaves the friction cones
    candidates_checked: int = 0
    detail: str = ""

    def plan(self):
        """The grasp as a :class:`grasp_opt.GraspPlan` (theta, pre-grasp, path, hand pose)."""
        from grasp_opt import GraspPlan

        return GraspPlan(self.theta, self.theta_pregrasp, self.path, self.transform_hand_to_world)

    def as_dict(self) -> dict:
        return {
            "kind": self.kind,
            "width": self.width,
            "contact_height": self.contact_height,
            "torque_arm": self.torque_arm,
            "preshape": self.preshape,
            "antipodal_excess_rad": self.antipodal_excess,
            "candidates_checked": self.candidates_checked,
            "transform_hand_to_world": self.transform_hand_to_world.tolist(),
            "theta": self.theta.tolist(),
        }


def _static_geom_box(xml: str) -> tuple[str, np.ndarray, np.ndarray]:
    """A static part's MJCF geom (``scene.static_xml``: a box, capsule or cylinder) as a box the collision checker
    takes: ``(name, half extents (m), transform_box_to_world)``; a capsule or cylinder is its bounding box."""
    import xml.etree.ElementTree as ET

    el = ET.fromstring(xml)
    kind = el.get("type", "sphere")
    size = np.array([float(v) for v in el.get("size", "").split()])
    pos = np.array([float(v) for v in el.get("pos", "0 0 0").split()])
    quat = np.array([float(v) for v in el.get("quat", "1 0 0 0").split()])
    if kind == "box" and len(size) == 3:
        half = size
    elif kind in ("capsule", "cylinder") and len(size) == 2:
        r, h = size
        half = np.array([r, r, h + (r if kind == "capsule" else 0.0)])
    else:
        raise SimError(f"static part {el.get('name')!r}: a {kind} geom of size {el.get('size')!r} has no box form")
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat([quat[1], quat[2], quat[3], quat[0]]).as_matrix()
    T[:3, 3] = pos
    return el.get("name", "static"), half, T


def _add_scene_obstacles(chk: CollisionChecker, scene: Scene, index: int) -> None:
    """The scene's other objects (their pieces at their poses) and its static parts (a rack's base and tines,
    terrain) added to ``chk``."""
    for j, other in enumerate(scene.objects):
        if j != index:
            for k, h in enumerate(_object_geometry(other.spec, other.transform_object_to_world).hulls_object):
                chk.add_convex(f"other/{j}/{k}", h, other.transform_object_to_world)
    for xml in scene.static_xml:
        name, half, T = _static_geom_box(xml)
        chk.add_box(f"static/{name}", half, T)


def _arm_checker(scene: Scene, geo_hulls, T_obj: np.ndarray) -> CollisionChecker:
    lay = scene.layout
    chk = CollisionChecker(scene.robot, margin=0.005, include_fingers=True)
    T_table = np.eye(4)
    T_table[:3, 3] = [lay.region_centre[0], 0.0, -lay.table_half_extents[2]]
    chk.add_box("table", lay.table_half_extents, T_table)
    for i, h in enumerate(geo_hulls):
        chk.add_convex(f"object/{i}", h, T_obj)
    return chk


def _path(robot: Robot, chk: CollisionChecker, theta_pre: np.ndarray, T_pre: np.ndarray, hand: np.ndarray):
    """Joint path home -> pre-grasp, collision-checked (fingers included) against table and object."""
    n_arm = robot.n_arm

    def free(q0, q1) -> bool:
        span = float(np.abs(q1[:n_arm] - q0[:n_arm]).max())
        for s in np.linspace(0.0, 1.0, max(2, int(span / 0.02) + 1)):
            th = q0 + s * (q1 - q0)
            if chk.check(th, stop_at_first=True).in_collision:
                return False
        return True

    home = robot.theta_home.copy()
    home[n_arm:] = hand
    if free(home, theta_pre):
        return np.array([home[:n_arm], theta_pre[:n_arm]])
    for lift in (0.25, 0.4):
        T_via = T_pre.copy()
        T_via[2, 3] += lift
        ik = solve_ik(robot, T_via, hand=hand, theta_init=theta_pre, **PREGRASP_TOLERANCE.kwargs())
        if ik.success and free(home, ik.theta) and free(ik.theta, theta_pre):
            return np.array([home[:n_arm], ik.theta[:n_arm], theta_pre[:n_arm]])
    return None


def ideal_grasp(
    scene: Scene,
    index: int | None = None,
    max_ik: int = 12,
    half_turn_twins: bool = False,
    wall_pinches: bool = False,
    wall_max_ik: int | None = 40,
    wall_config: WallGraspConfig | tuple[WallGraspConfig, ...] | None = None,
    scene_obstacles: bool = False,
) -> IdealGrasp:
    """The best-case grasp of object ``index`` (default the target) by the rule of this module's docstring.

    With ``half_turn_twins``, a candidate of a ``half_turn_symmetric`` hand that IK does not reach as given is tried
    turned half a turn about its approach axis (:func:`kinematics.grasp_poses`). With ``wall_pinches``, where none of
    the best ``max_ik`` section grasps passes, the wall pinches of the true surface
    (:func:`grasp_opt.methods.wall_grasps.wall_grasps`, the family ``geometric`` ranks after its section grasps; each
    approach line's best first; ``wall_config``: their :class:`~grasp_opt.WallGraspConfig`, None for its defaults,
    or several, whose pinches are tried in turn) are tried the same way, the best ``wall_max_ik`` of them (None: all).
    Both off by default: the calibration's ceiling is the section rule's. The arm, the hand's pre-shape and the path
    are checked against the table and the object; with ``scene_obstacles``, against the scene's other objects and
    static parts too (a rack's tines, its other dishes).

    Raises :class:`SimError` naming the reason when no candidate passes (none fits the hand, or none is
    reachable and collision-free).
    """
    return ideal_grasps(
        scene,
        index,
        1,
        max_ik,
        half_turn_twins=half_turn_twins,
        wall_pinches=wall_pinches,
        wall_max_ik=wall_max_ik,
        wall_config=wall_config,
        scene_obstacles=scene_obstacles,
    )[0]


def ideal_grasps(
    scene: Scene,
    index: int | None = None,
    count: int = 1,
    max_ik: int = 12,
    half_turn_twins: bool = False,
    wall_pinches: bool = False,
    wall_max_ik: int | None = 40,
    wall_config: WallGraspConfig | tuple[WallGraspConfig, ...] | None = None,
    scene_obstacles: bool = False,
) -> list[IdealGrasp]:
    """The first ``count`` candidates that pass :func:`ideal_grasp`'s checks, in its order (its options), best
    first: a benchmark may execute each to ask whether any grasp of the families lifts the object. Raises
    :class:`SimError` as :func:`ideal_grasp` does where none passes."""
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise SimError(f"count must be a whole number >= 1; got {count!r}")
    i = scene.target if index is None else index
    obj = scene.objects[i]
    robot = scene.robot
    meta = robot.metadata
    geo = _object_geometry(obj.spec, obj.transform_object_to_world)
    cap = hand_capacity(robot)
    cands = section_grasps(robot, geo.points, obj.spec.friction)
    walls = []
    if wall_pinches:
        configs = wall_config if isinstance(wall_config, tuple) else (wall_config,)
        for cfg in configs:
            walls += by_direction(wall_grasps(robot, geo.points, geo.points.points_world, config=cfg))
    if not cands and not walls:
        lim = object_limits(scene, i)
        raise SimError(
            f"no ideal grasp of {obj.spec.name} ({obj.spec.object_class}): no top-down pinch passes the approach "
            f"and closure checks (object's least width {lim.min_width * 100:.1f} cm, hand's opening "
            f"{cap.max_opening * 100:.1f} cm)" + (", nor a wall pinch" if wall_pinches else "")
        )
    chk = _arm_checker(scene, geo.hulls_object, obj.transform_object_to_world)
    if scene_obstacles:
        _add_scene_obstacles(chk, scene, i)
    chk_nofingers = CollisionChecker(robot, margin=0.001, include_fingers=False)  # the palm may come close
    chk_nofingers.add_obstacles_from(chk)
    tried = 0
    reasons = []
    seen = []

    def passing(candidates: list, budget: int | None):
        nonlocal tried
        used = 0
        for cand in candidates:
            if budget is not None and used >= budget:
                break
            if any(np.allclose(cand.T, s, atol=1e-6) for s in seen):
                continue
            seen.append(cand.T)
            tried += 1
            used += 1
            for T_hand in grasp_poses(robot, cand.T) if half_turn_twins else (cand.T,):
                ik = solve_ik(robot, T_hand, hand=cand.hand_values, seed=tried)
                if ik.success:
                    break
            if not ik.success:
                reasons.append("no IK")
                continue
            T_pre = meta.transform_pregrasp_to_world(T_hand)
            ik_pre = solve_ik(robot, T_pre, hand=cand.hand_values, theta_init=ik.theta, seed=tried)
            if not ik_pre.success or np.abs(ik_pre.theta - ik.theta).max() > 1.0:
                reasons.append("no IK for the pre-grasp near the grasp")
                continue
            if chk_nofingers.check(ik.theta, stop_at_first=True).in_collision:
                reasons.append("arm collides at the grasp")
                continue
            if chk.check(ik_pre.theta, stop_at_first=True).in_collision:
                reasons.append("collision at the pre-grasp")
                continue
            path = _path(robot, chk, ik_pre.theta, T_pre, cand.hand_values)
            if path is None:
                reasons.append("no collision-free path from home")
                continue
            yield IdealGrasp(
                ik.theta,
                ik_pre.theta,
                path,
                T_hand,
                cand.kind,
                cand.width,
                cand.contact_height,
                cand.torque_arm,
                cand.preshape,
                cand.antipodal_excess,
                len(cands) + len(walls),
                "",
            )

    found: list[IdealGrasp] = []
    for group, budget in ((cands, max_ik), (walls, wall_max_ik)):
        for grasp in passing(group, budget):
            found.append(grasp)
            if len(found) >= count:
                return found
        if found:  # the wall pinches are tried only where no section grasp passes
            return found
    raise SimError(
        f"no ideal grasp of {obj.spec.name} ({obj.spec.object_class}): {len(cands) + len(walls)} candidates passed "
        f"the hand checks; the best {tried} failed: {', '.join(sorted(set(reasons)))}"
    )
