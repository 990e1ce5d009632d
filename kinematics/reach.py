"""Reach: can the robot's hand centre get to a point (with a given approach direction), and how far off is it?

Two parts (docs/placement.md):

- a **reach map** per robot (:func:`reach_map`, cached per robot folder): the hand centre's positions over
  4,000 uniformly random configurations within the joint limits, in the robot's base frame, with the reach
  from the base origin (the largest distance sampled, overall and within 15 degrees of a direction) and
  the sample spacing. It does not depend on
  where the robot stands, so one map serves every placement.
- :func:`reach_check`: the point's distance beyond the reach in its direction and to the nearest sampled hand position
  (the workspace), then an IK attempt (:func:`kinematics.solve_ik`): position only without ``approach``, or
  the hand's approach axis (its x axis, world frame) along ``approach`` at 8 rolls about it.

The verdict is the IK's (``reachable``); the distances say how far to move the robot or the object when it
fails. :func:`placement_problem` says when the base's placement itself is the likely fault (upside down, or far
below the target), whatever the IK found: its sentence leads the message. Distances are in metres, points in
the world frame (``robot.transform_base_to_world`` honoured).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from kinematics._checks import as_finite_array
from kinematics.errors import InputError
from kinematics.ik import IKResult, solve_ik
from kinematics.robot import Robot

__all__ = ["ReachMap", "ReachResult", "placement_problem", "reach_check", "reach_map"]

N_SAMPLES = 4000  # hand-centre samples of a reach map (forward kinematics, once per robot folder)
N_ROLLS = 8  # rolls about the approach direction tried by the IK
#: A target higher above the base origin than this share of the arm's reach (the reach map's radius) is "far
#: above the base": the arm gets there only stretched up, where hardly an approach is left (the built-in robots
#: stand below or beside their targets, well under this share).
FAR_BELOW_FRACTION = 0.5


@dataclass(frozen=True)
class ReachMap:
    """The hand centre's sampled workspace of one robot, in its base frame (metres)."""

    robot: str
    samples_base: np.ndarray  # (N, 3) hand centres over random theta
    radius_m: float  # the largest distance of a sample from the base origin
    spacing_m: float  # median distance between a sample and its nearest neighbour
    tree: cKDTree = field(repr=False, compare=False)

    def radius_towards(self, point_base: np.ndarray, cone_deg: float = 15.0) -> float:
        """The reach (m) from the base origin in the direction of ``point_base``: the farthest sample within
        ``cone_deg`` of that direction (the global radius when no sample lies in the cone)."""
        n = np.linalg.norm(point_base)
        if n < 1e-9:
            return self.radius_m
        norms = np.linalg.norm(self.samples_base, axis=1)
        cos = self.samples_base @ (point_base / n) / np.maximum(norms, 1e-12)
        inside = cos >= np.cos(np.radians(cone_deg))
        return float(norms[inside].max()) if inside.any() else self.radius_m

    def distance_to_workspace(self, point_base: np.ndarray) -> float:
        """Distance (m) from a base-frame point to the nearest sampled hand centre, less the sample spacing
        (0 inside the sampled workspace)."""
        d, _ = self.tree.query(point_base)
        return float(max(0.0, d - self.spacing_m))


@dataclass(frozen=True)
class ReachResult:
    """What :func:`reach_check` found for one point (world frame, metres)."""

    reachable: bool  # the IK reached the point (and the approach, when given)
    position_reachable: bool  # the IK reached the point's position with some orientation
    point_world: np.ndarray
    approach_world: np.ndarray | None
    base_world: np.ndarray  # the robot's base origin
    distance_from_base_m: float
    reach_radius_m: float  # the reach from the base towards the point (ReachMap.radius_towards)
    beyond_reach_m: float  # distance beyond that reach (0 inside it)
    distance_to_workspace_m: float  # distance to the sampled hand positions (0 inside)
    ik: IKResult | None  # the best IK attempt
    placement: str | None = None  # :func:`placement_problem`: the base's placement is the likely fault

    @property
    def message(self) -> str:
        """One sentence: reachable or not, and by how much the robot or object must move; led by the
        placement problem where there is one."""
        return self.verdict if self.placement is None else f"{self.placement}; {self.verdict}"

    @property
    def verdict(self) -> str:
        """The message without the placement problem: reachable or not, and by how much to move."""
        p = _fmt(self.point_world)
        base = _fmt(self.base_world)
        if self.reachable:
            return f"the target at {p} is reachable ({self.distance_from_base_m:.2f} m from the base at {base})"
        if self.position_reachable and self.approach_world is not None:
            return (
                f"the target at {p} is within reach (base at {base}) but not with the hand approaching along "
                f"{_fmt(self.approach_world, 2)}; try another approach or move the robot"
            )
        if self.beyond_reach_m > 0:
            return (
                f"the target at {p} is {self.beyond_reach_m:.2f} m beyond the arm's reach from its base at {base} "
                f"({self.reach_radius_m:.2f} m in that direction); move the robot or the object "
                "(docs/placement.md)"
            )
        if self.distance_to_workspace_m > 0:
            return (
                f"the target at {p} is within {self.reach_radius_m:.2f} m of the base at {base} but "
                f"{self.distance_to_workspace_m:.2f} m from every hand position the arm reaches (joint limits); "
                "move the robot or the object (docs/placement.md)"
            )
        return (
            f"the target at {p} lies in the arm's sampled workspace (base at {base}) but the IK found no "
            "configuration; it may be at the workspace's edge: move the robot or the object a little closer"
        )


def _fmt(v: np.ndarray, digits: int = 3) -> str:
    return "(" + ", ".join(f"{x:.{digits}f}" for x in v) + ")"


_CACHE: dict[tuple[str, str], ReachMap] = {}


def reach_map(robot: Robot, n_samples: int = N_SAMPLES, seed: int = 0) -> ReachMap:
    """The robot's :class:`ReachMap` (cached per robot folder and name for the default arguments)."""
    key = (str(Path(robot.folder)), robot.name)
    default = n_samples == N_SAMPLES and seed == 0
    if default and key in _CACHE:
        return _CACHE[key]
    rng = np.random.default_rng(seed)
    thetas = robot.random_theta(rng, int(n_samples))
    saved = robot.transform_base_to_world
    try:
        robot.set_base(np.eye(4))
        pts = np.array([robot.hand_pose(t)[:3, 3] for t in thetas])
    finally:
        robot.set_base(saved)
    tree = cKDTree(pts)
    d, _ = tree.query(pts, k=2)
    m = ReachMap(robot.name, pts, float(np.linalg.norm(pts, axis=1).max()), float(np.median(d[:, 1])), tree)
    if default:
        _CACHE[key] = m
    return m


def _frames_along(approach: np.ndarray) -> list[np.ndarray]:
    """Rotations whose x axis (the hand's approach) is ``approach``, at N_ROLLS rolls about it."""
    x = approach / np.linalg.norm(approach)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y0 = np.cross(helper, x)
    y0 /= np.linalg.norm(y0)
    z0 = np.cross(x, y0)
    out = []
    for a in np.linspace(0.0, 2 * np.pi, N_ROLLS, endpoint=False):
        y = np.cos(a) * y0 + np.sin(a) * z0
        out.append(np.c_[x, y, np.cross(x, y)])
    return out


def reach_check(robot: Robot, point_world, approach=None, seed: int = 0) -> ReachResult:
    """Whether ``robot``'s hand centre reaches ``point_world`` (3,), optionally with its approach axis along
    ``approach`` (3, world, any length), and the distances to the workspace (see the module docstring).

    Raises :class:`~kinematics.errors.InputError` for a point or approach that is not 3 finite numbers, or a
    zero approach.
    """
    p = as_finite_array(point_world, "point_world", (3,))
    a = None
    if approach is not None:
        a = as_finite_array(approach, "approach", (3,))
        if np.linalg.norm(a) < 1e-9:
            raise InputError("approach must be a non-zero direction (world frame), e.g. (0, 0, -1) for top-down")
        a = a / np.linalg.norm(a)
    T = robot.transform_base_to_world
    p_base = np.linalg.inv(T)[:3, :3] @ p + np.linalg.inv(T)[:3, 3]
    rmap = reach_map(robot)
    dist = float(np.linalg.norm(p_base))
    radius = rmap.radius_towards(p_base)
    beyond = max(0.0, dist - radius)
    to_ws = rmap.distance_to_workspace(p_base)
    target = np.eye(4)
    target[:3, 3] = p
    best: IKResult | None = None
    pos_ok = False
    ok = False
    if beyond < 0.05:  # well outside the sphere no IK can succeed; skip its cost
        pos = solve_ik(robot, target, seed=seed, max_restarts=6, rotation_weight=0.0, position_tolerance=2e-3)
        best, pos_ok = pos, pos.success
        ok = pos_ok and a is None
        if pos_ok and a is not None:
            for k, R in enumerate(_frames_along(a)):
                target[:3, :3] = R
                res = solve_ik(
                    robot,
                    target,
                    seed=seed + k,
                    max_restarts=2,
                    position_tolerance=2e-3,
                    rotation_tolerance=2e-2,
                    theta_init=pos.theta,
                )
                if (
                    best is None
                    or best is pos
                    or res.position_error + res.rotation_error < (best.position_error + best.rotation_error)
                ):
                    best = res
                if res.success:
                    ok = True
                    break
    if pos_ok:  # the IK's verdict overrides the sampled estimate
        beyond, to_ws = 0.0, 0.0
    return ReachResult(
        ok, pos_ok, p, a, T[:3, 3].copy(), dist, radius, beyond, to_ws, best, placement_problem(robot, p)
    )


def placement_problem(robot: Robot, point_world) -> str | None:
    """A sentence where the robot's placement (``robot.transform_base_to_world``) is the likely reason it
    cannot grasp at ``point_world`` (3,) whatever the IK says: the base upside down (its z axis more than 120
    degrees from the world's), or the point higher above the base origin than :data:`FAR_BELOW_FRACTION` of the
    arm's reach; None otherwise."""
    p = as_finite_array(point_world, "point_world", (3,))
    T = robot.transform_base_to_world
    z_axis = T[:3, 2]
    if z_axis[2] < -0.5:
        return (
            f"the base is upside down (its z axis points along {_fmt(z_axis, 2)} in the world, z up): check the "
            "rotation of transform_base_to_world (docs/placement.md)"
        )
    height = float(p[2] - T[2, 3])
    radius = reach_map(robot).radius_m
    if height > FAR_BELOW_FRACTION * radius:
        return (
            f"the base is far below the target: {height:.2f} m, {height / radius:.0%} of the arm's {radius:.2f} m "
            "reach, so the arm gets there only stretched up; raise the base to about the table's height "
            "(transform_base_to_world's z, docs/placement.md)"
        )
    return None
