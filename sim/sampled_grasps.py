"""Best-case grasps sampled around the true object: the judge's calibration source that shares no method's rule.

:mod:`sim.ideal_grasps` builds its calibration grasp with the same section rule as the planner's ``geometric``
method, so a calibration on it is no independent check of that method. This module samples many grasps
around the true object instead, with no section rule, executes them and keeps the best: the hand's ceiling.
It reads only ground truth (the target's ``spec.parts`` at ``transform_object_to_world``, the table top at
z = 0, the robot's hand metadata, hand table and collision geometry), never a class name.

1. **Surface.** Every part is sampled into surface points with their outward normals, 3 mm apart
   (:func:`surface_samples`; box faces, sphere, ellipsoid, capsule and cylinder normals analytically, a mesh
   piece's from its convex hull's facets); points inside another part (by more than 1 mm) are dropped, so the
   union's inner faces are not grasped.
2. **Candidates** (:class:`GraspSampler`), by the hand's kind:

   - a **two-finger gripper** (every hand dof closes, two fingertips: katana_gripper): an **antipodal pair**,
     a random surface point and a random partner among the points whose normals oppose the segment between
     them within the friction cone (half-angle ``atan(cone_scale * friction)``) at both ends, the pair no
     wider than the hand's opening (:func:`kinematics.hand_table`) less the clearance on both sides. The
     closing axis runs along the pair, the hand centre sits at its middle shifted along the approach by a
     sampled depth (the pair between the pads, from the palm's front to the fingertips), the approach is a
     random direction perpendicular to the closing axis at most ``max_tilt_deg`` from straight down (never
     from below the table); pre-shape fully open or fitted (the pair's width plus ``fit_margin`` each side,
     within hand.json's pre-shape range), each half the time;
   - any other hand (a spread dof, three fingers: the BarrettHand): an **approach**: a direction from the
     upper hemisphere (tilt from straight down uniform in [0, ``max_tilt_deg``], azimuth uniform) towards the object's
     centre of mass or a random surface point (``centre_probability``), a random roll about it, the hand
     backed off along it until the palm's front face is a sampled gap (``palm_gap``) before the first object
     point in the palm's footprint; pre-shape: the closing dofs at one random value of their hand.json
     pre-shape range, a spread dof at its range's low end (fingers 1 and 2 together), at the tripod spread
     (:func:`kinematics.closing_table.tripod_spread`) or uniform in its range (a quarter, a quarter, a half).

   Every candidate belongs to one **grasp family** by contact (``SampledGrasp.family``, also in its ``params``;
   the split is ``SamplingConfig.families``, n candidates shared by weight, a family that finds fewer leaving
   the rest to the others):

   - ``enclose``: the draws above (the approach at most ``max_tilt_deg`` from straight down);
   - ``rim_pinch``: the closing axis across a thin wall, wire, ledge or edge with the fingertips straddling it
     (a plate's rim, a bowl's or mug's lip, a helmet's visor, a coil's wire, a boot's shaft): an antipodal pair
     at most ``rim_max_width`` wide whose first point is at most ``rim_depth`` below the object's top near it
     or ``rim_edge`` inside its horizontal outline, the pair at most ``rim_tip_band`` behind the closing
     fingertips, the approach perpendicular to the closing axis anywhere from straight down to level (a
     vertical closing axis across a ledge is reached level), the pre-shape fitted (for the BarrettHand the
     pinch table's spread, fingers 1 and 2 side by side against the thumb, at the narrowest flex the
     pre-shape range allows); any hand;
   - ``side``: the draws of ``enclose`` with the approach within ``side_band_deg`` of horizontal (tall
     objects, an object beside a neighbour; an antipodal pair's closing axis may then be vertical).

   Kinematic rejection: the hand alone at its pre-shape (its collision geometry, fingers included,
   :class:`kinematics.CollisionChecker` with ``clearance`` as margin) must not touch the table or the object's
   parts (convex hulls, as :mod:`sim.ideal_grasps` checks the arm) at the grasp, at the pre-grasp (backed off
   by the robot's ``pregrasp_standoff``) and at poses evenly between, at least ``approach_checks - 2`` and
   at most ``approach_step`` apart (so that no finger passes through a thin wall unseen). A seeded
   generator (``numpy.random.default_rng([seed, scene.seed])``) makes the candidates reproducible.
3. **Floating mode** (:func:`floating_trial`): each candidate becomes a :class:`grasp_opt.GraspPlan` the
   floating executor runs unchanged. The floating executor reads only the hand's poses (the forward kinematics
   of ``theta`` and ``theta_pregrasp``), so no IK at the candidate is needed: the plan's robot stands at a
   virtual base that puts its hand at the candidate (a scene copy whose robot is ``robot.placed(B)``; the
   floating-hand model does not depend on the base), with one arm configuration pair per robot, solved
   once, whose two hand poses differ by exactly the pre-grasp standoff along the approach.
   :func:`best_of_n` executes every candidate; the scene is graspable by the hand when any lifts (the
   ceiling), robustly when any is a robust success (lift, hold and the 6-direction 1 g disturbance).
4. **Arm mode** (:func:`arm_plan`): the floating successes in turn (robust successes first, then by draw),
   each with IK for the grasp and the pre-grasp at the scene's real base, the arm checked against the table
   and the object and a collision-checked joint path from home (the same checks and path as
   :func:`sim.ideal_grasps.ideal_grasp`); the first that has all is the scene's arm grasp, executed in arm
   mode.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from grasp_opt import GraspPlan, least_width
from kinematics import CollisionChecker, Robot, hand_table, solve_ik
from kinematics.closing_table import tripod_spread
from kinematics.surface_samples import box_surface_points, cylinder_surface_points, hull_surface_points, sphere_points
from sim.errors import SimError
from sim.ideal_grasps import _arm_checker, _object_geometry, _part_centroid, _path, _rot
from sim.objects import ObjectSpec, Primitive
from sim.scene import Scene

__all__ = [
    "FAMILIES",
    "BestOfN",
    "GraspSampler",
    "SampledGrasp",
    "SampledGrasps",
    "SamplingConfig",
    "SurfaceSamples",
    "arm_plan",
    "best_of_n",
    "floating_plan",
    "floating_trial",
    "least_part_width",
    "sample_grasps",
    "surface_samples",
]

SURFACE_SPACING = 0.003  # m between surface samples
INSIDE_TOLERANCE = 0.001  # m: a sample deeper than this inside another part is an inner face, dropped
MIN_CONTACT_Z = 0.002  # m above the table top: lower samples rest on the table (no finger gets there)
FAMILIES = ("enclose", "rim_pinch", "side")  # grasp families by contact (see the module docstring)


# ---------------------------------------------------------------------------- surface samples with normals
@dataclass(frozen=True)
class SurfaceSamples:
    """The object's outer surface in the world frame: points ``(N, 3)`` (m), outward unit normals ``(N, 3)``,
    the part each point is on ``(N,)`` and the centre of mass (uniform density)."""

    points: np.ndarray
    normals: np.ndarray
    part: np.ndarray
    com: np.ndarray


def _normalised(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 1e-12, n, 1.0)


def _local_samples(p: Primitive, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Surface points and outward normals of one part in its own frame (before ``pos``/``quat``)."""
    s = np.asarray(p.size, float)
    if p.kind == "box":
        q = box_surface_points(s, step)
        ax = np.argmax(np.abs(q) - s, axis=1)  # the face each point is on (0 off its plane)
        n = np.zeros_like(q)
        n[np.arange(len(q)), ax] = np.sign(q[np.arange(len(q)), ax])
        return q, n
    if p.kind == "sphere":
        u = sphere_points(max(20, int(4 * np.pi * s[0] ** 2 / step**2)))
        return u * s[0], u
    if p.kind == "ellipsoid":
        area = 4 * np.pi * ((s[0] * s[1]) ** 1.6 / 3 + (s[0] * s[2]) ** 1.6 / 3 + (s[1] * s[2]) ** 1.6 / 3) ** (1 / 1.6)
        q = sphere_points(max(20, int(area / step**2))) * s
        return q, _normalised(q / s**2)
    if p.kind == "capsule":
        q = cylinder_surface_points(s[0], s[1], step, caps="round")
        axis = np.c_[np.zeros((len(q), 2)), np.clip(q[:, 2], -s[1], s[1])]
        return q, _normalised(q - axis)
    if p.kind == "cylinder":
        q = cylinder_surface_points(s[0], s[1], step)
        rho = np.hypot(q[:, 0], q[:, 1])
        side = (s[0] - rho) <= (s[1] - np.abs(q[:, 2]))  # nearer the side than a cap
        n = np.where(side[:, None], _normalised(np.c_[q[:, :2], np.zeros(len(q))]), 0.0)
        n[~side, 2] = np.sign(q[~side, 2])
        return q, n
    if p.kind == "mesh":
        v = np.asarray(p.vertices, float)
        eq = ConvexHull(v).equations
        q = hull_surface_points(v, step)
        facet = np.argmax(q @ eq[:, :3].T + eq[:, 3], axis=1)  # the facet each point lies on (distance ~0)
        return q, eq[facet, :3]
    raise SimError(
        f"primitive kind {p.kind!r} cannot be sampled (known: box, sphere, ellipsoid, capsule, cylinder, mesh)"
    )


def _inside(p: Primitive, q: np.ndarray, tol: float) -> np.ndarray:
    """Which points ``q`` (the part's own frame) lie deeper than ``tol`` inside the part."""
    s = np.asarray(p.size, float)
    if p.kind == "box":
        return np.all(np.abs(q) < s - tol, axis=1)
    if p.kind == "sphere":
        return np.linalg.norm(q, axis=1) < s[0] - tol
    if p.kind == "ellipsoid":
        return np.linalg.norm(q / (s - tol).clip(1e-6), axis=1) < 1.0
    if p.kind == "capsule":
        axis = np.c_[np.zeros((len(q), 2)), np.clip(q[:, 2], -s[1], s[1])]
        return np.linalg.norm(q - axis, axis=1) < s[0] - tol
    if p.kind == "cylinder":
        return (np.hypot(q[:, 0], q[:, 1]) < s[0] - tol) & (np.abs(q[:, 2]) < s[1] - tol)
    if p.kind == "mesh":
        eq = ConvexHull(np.asarray(p.vertices, float)).equations
        return np.all(q @ eq[:, :3].T + eq[:, 3] < -tol, axis=1)
    raise SimError(f"primitive kind {p.kind!r} has no inside test")


def surface_samples(spec: ObjectSpec, transform_object_to_world: np.ndarray, step: float = SURFACE_SPACING):
    """:class:`SurfaceSamples` of the object ``spec`` at ``transform_object_to_world`` (see the module docstring)."""
    T = np.asarray(transform_object_to_world, float)
    pts, nrm, part = [], [], []
    frames = [(_rot(p.quat), np.asarray(p.pos, float)) for p in spec.parts]
    for k, p in enumerate(spec.parts):
        q, n = _local_samples(p, step)
        R, t = frames[k]
        obj = q @ R.T + t
        keep = np.ones(len(obj), bool)
        for j, other in enumerate(spec.parts):
            if j != k:
                Rj, tj = frames[j]
                keep &= ~_inside(other, (obj - tj) @ Rj, INSIDE_TOLERANCE)
        pts.append(obj[keep])
        nrm.append(n[keep] @ R.T)
        part.append(np.full(int(keep.sum()), k))
    P = np.vstack(pts) @ T[:3, :3].T + T[:3, 3]
    N = np.vstack(nrm) @ T[:3, :3].T
    vols = np.array([p.volume() for p in spec.parts])
    com = (np.array([_part_centroid(p) for p in spec.parts]) * vols[:, None]).sum(0) / vols.sum()
    return SurfaceSamples(P, _normalised(N), np.concatenate(part), T[:3, :3] @ com + T[:3, 3])


def least_part_width(scene: Scene, index: int | None = None) -> float:
    """The least horizontal caliper width (m) over the target's parts (each part's own surface samples at its
    pose): where even this exceeds the hand's opening, no part of the object fits between the fingers."""
    obj = scene.objects[scene.target if index is None else index]
    s = surface_samples(obj.spec, obj.transform_object_to_world, 0.005)
    return float(min(least_width(s.points[s.part == k]) for k in np.unique(s.part)))


# ---------------------------------------------------------------------------- candidates
@dataclass(frozen=True)
class SamplingConfig:
    """How candidates are drawn and rejected (m, degrees)."""

    clearance: float = 0.003  # the open hand's margin to the table and the object (grasp, pre-grasp, between)
    approach_checks: int = 3  # poses checked on the straight approach, pre-grasp and grasp included (>= 2)
    approach_step: float = 0.01  # ... and at most this far apart (m): no finger passes through a thin wall
    max_tilt_deg: float = 80.0  # the approach at most this far from straight down
    cone_scale: float = 1.0  # antipodal pairs: friction cone half-angle atan(cone_scale * friction)
    min_pair_width: float = 0.002  # antipodal pairs at least this far apart
    fit_margin: float = 0.02  # fitted pre-shape: the pair's width plus this on each side
    palm_gap: tuple[float, float] = (0.005, 0.08)  # approach candidates: palm front to the first object point
    centre_probability: float = 0.5  # approach candidates: towards the centre of mass (else a surface point)
    pinch_probability: float = 0.5  # a hand with a spread dof or 3+ fingers: share of antipodal (pinch) draws
    max_draws_per_candidate: int = 200  # give up after this many draws per requested candidate
    # the family mix: (family, weight); n candidates are split by weight (largest remainders), a family that
    # finds fewer than its share leaves the rest to the others in this order
    families: tuple[tuple[str, float], ...] = (("enclose", 0.5), ("rim_pinch", 0.25), ("side", 0.25))
    rim_max_width: float = 0.04  # rim pinch: the pair at most this wide (a thin wall, wire or edge)
    rim_depth: float = 0.02  # rim pinch: the first contact at most this far below the object's top near it
    rim_edge: float = 0.01  # rim pinch: ... or at most this far inside the object's horizontal outline
    rim_tip_band: float = 0.005  # rim pinch: the pair this far at most behind the closing fingertips
    side_band_deg: float = 30.0  # side: the approach within this of horizontal

    def validate(self) -> SamplingConfig:
        names = [f for f, _ in self.families]
        unknown = sorted(set(names) - set(FAMILIES))
        if unknown or len(set(names)) != len(names):
            raise SimError(f"SamplingConfig.families names each of {', '.join(FAMILIES)} at most once; got {names}")
        weights = [w for _, w in self.families]
        if any(not np.isfinite(w) or w < 0 for w in weights) or sum(weights) <= 0:
            raise SimError(f"SamplingConfig.families weights must be >= 0 with a positive sum; got {weights}")
        if not self.approach_step > 0.0:
            raise SimError(f"SamplingConfig.approach_step must be positive; got {self.approach_step}")
        if not 0.0 < self.side_band_deg <= 90.0:
            raise SimError(f"SamplingConfig.side_band_deg must be in (0, 90]; got {self.side_band_deg}")
        if not 0.0 < self.rim_max_width:
            raise SimError(f"SamplingConfig.rim_max_width must be positive; got {self.rim_max_width}")
        if self.approach_checks < 2:
            raise SimError(
                f"SamplingConfig.approach_checks must be >= 2 (pre-grasp and grasp); got {self.approach_checks}"
            )
        if not 0.0 < self.max_tilt_deg <= 90.0:
            raise SimError(f"SamplingConfig.max_tilt_deg must be in (0, 90]; got {self.max_tilt_deg}")
        if not (0.0 <= self.palm_gap[0] < self.palm_gap[1]):
            raise SimError(f"SamplingConfig.palm_gap must be (low, high) with 0 <= low < high; got {self.palm_gap}")
        return self


@dataclass(frozen=True)
class SampledGrasp:
    """One candidate (world frame, m): the hand pose at the grasp, the pre-shape (hand dof values), its grasp
    ``family``, how it was drawn (``kind`` "antipodal" or "approach"; for a pair its points, normals and width)
    and its draw number."""

    transform_hand_to_world: np.ndarray
    hand: np.ndarray
    kind: str
    draw: int
    contacts: np.ndarray | None = None  # (2, 3) the antipodal pair
    normals: np.ndarray | None = None  # (2, 3) their outward normals
    width: float = float("nan")  # m between the pair
    params: dict = field(default_factory=dict)  # the drawn values (family, tilt_deg, depth or palm_gap, ...)
    family: str = "enclose"  # the grasp family by contact: "enclose", "rim_pinch" or "side"

    def as_dict(self) -> dict:
        return {
            "family": self.family,
            "kind": self.kind,
            "draw": self.draw,
            "width": self.width,
            "hand": self.hand.tolist(),
            "transform_hand_to_world": self.transform_hand_to_world.tolist(),
            "contacts": None if self.contacts is None else self.contacts.tolist(),
            "params": self.params,
        }


@dataclass(frozen=True)
class SampledGrasps:
    """The candidates of one scene and what the sampler did: ``draws`` and the rejections by reason."""

    grasps: list[SampledGrasp]
    draws: int
    rejected: dict[str, int]
    seconds: float
    family_draws: dict[str, int] = field(default_factory=dict)  # draws per family

    def by_family(self) -> dict[str, int]:
        """Candidates per family."""
        out: dict[str, int] = {}
        for g in self.grasps:
            out[g.family] = out.get(g.family, 0) + 1
        return out


class _HandChecker:
    """The hand alone (palm and fingers, no arm) at a hand pose and pre-shape against the table and the object:
    a :class:`kinematics.CollisionChecker` on a copy of the robot whose base is moved so that the hand is there."""

    def __init__(self, scene: Scene, hulls, T_obj: np.ndarray, clearance: float):
        robot = scene.robot
        self.robot = robot.placed(np.eye(4))
        self.n_arm = robot.n_arm
        self.theta = robot.theta_home.copy()
        self.hand_inv = np.linalg.inv(self.robot.hand_pose(self.theta))
        meta = robot.metadata
        hand_bodies = {meta.hand_root_body, *meta.finger_bodies}
        chk = CollisionChecker(self.robot, margin=clearance, include_fingers=True)
        chk.active_geometry = [i for i in chk.active_geometry if robot.geometry_bodies[i] in hand_bodies]
        lay = scene.layout
        T_table = np.eye(4)
        T_table[:3, 3] = [lay.region_centre[0], 0.0, -lay.table_half_extents[2]]
        chk.add_box("table", lay.table_half_extents, T_table)
        for i, h in enumerate(hulls):
            chk.add_convex(f"object/{i}", h, T_obj)
        self.chk = chk

    def collides(self, T_hand: np.ndarray, hand: np.ndarray) -> bool:
        self.robot.set_base(T_hand @ self.hand_inv)
        th = self.theta.copy()
        th[self.n_arm :] = hand
        return self.chk.check(th, stop_at_first=True).in_collision


def _frame(a: np.ndarray, y: np.ndarray, origin: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.c_[a, y, np.cross(a, y)]
    T[:3, 3] = origin
    return T


class GraspSampler:
    """Draws collision-free candidate grasps of the scene's target (see the module docstring)."""

    def __init__(self, scene: Scene, config: SamplingConfig | None = None):
        self.scene = scene
        self.cfg = (config or SamplingConfig()).validate()
        robot = scene.robot
        meta = robot.metadata
        obj = scene.objects[scene.target]
        self.friction = float(obj.spec.friction)
        self.surface = surface_samples(obj.spec, obj.transform_object_to_world)
        self.pool = np.flatnonzero(self.surface.points[:, 2] > MIN_CONTACT_Z)
        geo = _object_geometry(obj.spec, obj.transform_object_to_world)
        self.checker = _HandChecker(scene, geo.hulls_object, obj.transform_object_to_world, self.cfg.clearance)
        self.table = hand_table(robot)
        self.meta = meta
        dofs = meta.hand_dofs
        self.gripper = all(d.closing for d in dofs) and len(meta.fingertip_frames) <= 2
        self.ranges = list(zip(*(b.tolist() for b in meta.preshape_bounds()), strict=True))
        self.closing = np.array([d.closing for d in dofs])
        self.tripod = tripod_spread(robot)
        palm = self.table.static_points
        self.palm_face = float(self.table.palm_face)
        self.palm_radius = float(np.hypot(palm[:, 1], palm[:, 2]).max())
        self.cos_tilt = float(np.cos(np.radians(self.cfg.max_tilt_deg)))
        self.rim = np.flatnonzero(
            _rim_mask(self.surface.points, self.cfg.rim_depth, self.cfg.rim_edge)
            & (self.surface.points[:, 2] > MIN_CONTACT_Z)
        )

    def tilt_band(self, family: str) -> tuple[float, float]:
        """The family's approach tilt from straight down, (least, most) in radians: ``enclose`` up to
        ``max_tilt_deg``, ``rim_pinch`` up to horizontal (a vertical closing axis across a ledge needs a level
        approach), ``side`` within ``side_band_deg`` of horizontal."""
        if family == "side":
            return float(np.radians(90.0 - self.cfg.side_band_deg)), float(np.pi / 2)
        if family == "rim_pinch":
            return 0.0, float(np.pi / 2)
        return 0.0, float(np.radians(self.cfg.max_tilt_deg))

    # ------------------------------------------------------------------ the two kinds of draw
    def _preshape_fitted(self, width: float) -> np.ndarray:
        """The closing dofs where the pads are ``width`` apart (clipped to the pre-shape range)."""
        t = self.table
        gap = t.tip_gap
        u = float(np.interp(width, gap[::-1], t.u[::-1])) if width < gap[0] else 0.0
        vals = t.values[0] + u * (t.values[-1] - t.values[0])
        lo = np.array([min(r) for r in self.ranges])
        hi = np.array([max(r) for r in self.ranges])
        return np.clip(vals, lo, hi)

    def _draw_antipodal(self, rng, family: str = "enclose") -> tuple[SampledGrasp | None, str]:
        s, cfg = self.surface, self.cfg
        rim = family == "rim_pinch"
        if rim and not len(self.rim):
            return None, "no rim point"
        i = int(rng.choice(self.rim if rim else self.pool))
        p1, n1 = s.points[i], s.normals[i]
        v = s.points - p1
        dist = np.linalg.norm(v, axis=1)
        wmax = self.table.max_opening - 2 * cfg.clearance
        if rim:
            wmax = min(wmax, cfg.rim_max_width)
        ok = (dist > cfg.min_pair_width) & (dist < wmax)
        dh = v / np.where(dist > 1e-12, dist, 1.0)[:, None]
        cos_c = np.cos(np.arctan(cfg.cone_scale * self.friction))
        ok &= (dh @ -n1 >= cos_c) & (np.einsum("ij,ij->i", s.normals, dh) >= cos_c)
        ok &= s.points[:, 2] > MIN_CONTACT_Z
        cand = np.flatnonzero(ok)
        if not len(cand):
            return None, "no antipodal partner"
        j = int(rng.choice(cand))
        p2, n2 = s.points[j], s.normals[j]
        y = dh[j]
        if rng.random() < 0.5:  # either finger on either point
            y = -y
        a = self._approach_about(y, family, rng)
        if a is None:
            return None, "closing axis too steep for the family's approach"
        down = np.array([0.0, 0.0, -1.0])
        t = self.table
        x_lo = self.palm_face + t.fingertip_radius + cfg.clearance
        u_w = float(np.interp(dist[j], t.tip_gap[::-1], t.u[::-1]))  # where the closing tips are the pair's width apart
        x_hi = max(x_lo, float(np.interp(u_w, t.u, t.tip_depth)) - t.fingertip_radius)
        if rim:  # the fingertips straddle the wall: the pair just behind the closing tips
            x_lo = max(x_lo, x_hi - cfg.rim_tip_band)
        x_c = rng.uniform(x_lo, x_hi)  # the pair's depth in the hand frame (approach coordinate)
        mid = 0.5 * (p1 + p2)
        T = _frame(a, y, mid - x_c * a)
        width = float(dist[j])
        if not rim and rng.random() < 0.5:
            hand = self.table.values[0].copy()
            hand = np.clip(hand, [min(r) for r in self.ranges], [max(r) for r in self.ranges])
        else:  # fitted; a rim pinch always (the narrowest pre-shape the range allows, spread of the pinch table)
            hand = self._preshape_fitted(width + 2 * cfg.fit_margin)
        params = {"family": family, "tilt_deg": float(np.degrees(np.arccos(np.clip(a @ down, -1, 1)))),
                  "depth": float(x_c)}  # fmt: skip
        return (
            SampledGrasp(T, hand, "antipodal", 0, np.array([p1, p2]), np.array([n1, n2]), width, params, family),
            "",
        )

    def _approach_about(self, y: np.ndarray, family: str, rng) -> np.ndarray | None:
        """A random approach perpendicular to the closing axis ``y`` whose tilt from straight down lies in the
        family's band (:meth:`tilt_band`), uniform in the angle about ``y``; None when there is none."""
        lo, hi = self.tilt_band(family)
        down = np.array([0.0, 0.0, -1.0])
        a0 = down - (down @ y) * y
        if np.linalg.norm(a0) < 1e-6:  # a vertical closing axis: every perpendicular approach is level
            if hi < np.pi / 2 - 1e-9:
                return None
            az = rng.uniform(0.0, 2 * np.pi)
            a = np.array([np.cos(az), np.sin(az), 0.0])
            return _normalised(a - (a @ y) * y)
        a0 /= np.linalg.norm(a0)
        c0 = float(a0 @ down)  # cosine of the most downward approach's tilt
        cos_lo, cos_hi = np.cos(lo), np.cos(hi)
        if c0 < cos_hi - 1e-12:
            return None
        phi_lo = float(np.arccos(np.clip(cos_lo / c0, -1.0, 1.0))) if c0 > 1e-12 else np.pi / 2
        phi_hi = float(np.arccos(np.clip(cos_hi / c0, -1.0, 1.0))) if c0 > 1e-12 else np.pi / 2
        phi = rng.uniform(phi_lo, phi_hi) * (1.0 if rng.random() < 0.5 else -1.0)
        return np.cos(phi) * a0 + np.sin(phi) * np.cross(y, a0)

    def _draw_approach(self, rng, family: str = "enclose") -> tuple[SampledGrasp | None, str]:
        s, cfg = self.surface, self.cfg
        tilt = rng.uniform(*self.tilt_band(family))  # uniform in the angle: denser near straight down
        cos_t, sin_t = np.cos(tilt), np.sin(tilt)
        az = rng.uniform(0.0, 2 * np.pi)
        a = -np.array([sin_t * np.cos(az), sin_t * np.sin(az), cos_t])
        centre = rng.random() < cfg.centre_probability
        target = s.com if centre else s.points[int(rng.choice(self.pool))]
        ref = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.99 else np.array([1.0, 0.0, 0.0])
        y0 = np.cross(a, ref)
        y0 /= np.linalg.norm(y0)
        roll = rng.uniform(0.0, 2 * np.pi)
        y = np.cos(roll) * y0 + np.sin(roll) * np.cross(a, y0)
        rel = s.points - target
        t_along = rel @ a
        perp = np.linalg.norm(rel - t_along[:, None] * a, axis=1)
        foot = perp < self.palm_radius
        t_min = float(t_along[foot].min()) if foot.any() else 0.0
        gap = rng.uniform(*cfg.palm_gap)
        T = _frame(a, y, target + (t_min - self.palm_face - gap) * a)
        u = rng.uniform()
        hand = np.empty(len(self.ranges))
        for k, (lo, hi) in enumerate(self.ranges):
            if self.closing[k]:
                hand[k] = lo + u * (hi - lo)
            else:
                r = rng.random()
                if r < 0.25:
                    hand[k] = lo
                elif r < 0.5 and self.tripod is not None and lo <= self.tripod <= hi:
                    hand[k] = self.tripod
                else:
                    hand[k] = rng.uniform(lo, hi)
        params = {"family": family, "tilt_deg": float(np.degrees(tilt)), "palm_gap": float(gap),
                  "target": "centre" if centre else "surface", "footprint": bool(foot.any())}  # fmt: skip
        return SampledGrasp(T, hand, "approach", 0, params=params, family=family), ""

    def draw(self, family: str, rng) -> tuple[SampledGrasp | None, str]:
        """One draw of the family (before the collision check): ``rim_pinch`` an antipodal pair across a thin
        wall; ``enclose`` and ``side`` a pair for a two-finger gripper, for another hand a pair with
        ``pinch_probability`` else an approach."""
        if family not in FAMILIES:
            raise SimError(f"unknown grasp family {family!r}; known: {', '.join(FAMILIES)}")
        if family == "rim_pinch" or self.gripper or rng.random() < self.cfg.pinch_probability:
            return self._draw_antipodal(rng, family)
        return self._draw_approach(rng, family)

    # ------------------------------------------------------------------ rejection and the loop
    def reject(self, g: SampledGrasp) -> str:
        """Why the candidate is kinematically impossible ('' when it is not): the open hand touches the table
        or the object at the grasp, at the pre-grasp or on the straight approach between (``approach_checks``
        poses or more, at most ``approach_step`` apart)."""
        chk = self.checker
        T, T_pre = g.transform_hand_to_world, self.meta.transform_pregrasp_to_world(g.transform_hand_to_world)
        if chk.collides(T, g.hand):
            return "hand collides at the grasp"
        if chk.collides(T_pre, g.hand):
            return "hand collides at the pre-grasp"
        span = float(np.linalg.norm(T_pre[:3, 3] - T[:3, 3]))
        checks = max(self.cfg.approach_checks, int(np.ceil(span / self.cfg.approach_step)) + 1)
        for s in np.linspace(0.0, 1.0, checks)[1:-1]:
            Ts = T.copy()
            Ts[:3, 3] = (1 - s) * T_pre[:3, 3] + s * T[:3, 3]
            if chk.collides(Ts, g.hand):
                return "hand collides on the approach"
        return ""

    def sample(self, n: int, seed: int = 0) -> SampledGrasps:
        """``n`` collision-free candidates split over the families by ``SamplingConfig.families`` (largest
        remainders; families in the config's order). Each family draws until it has its share or
        ``max_draws_per_candidate`` draws per share; what a family could not find, the families that did not run
        out then draw in the config's order, with the same budget per candidate (fewer than ``n`` when none
        finds them)."""
        if n < 1:
            raise SimError(f"n must be a positive number of candidates; got {n}")
        t0 = time.perf_counter()
        rng = np.random.default_rng([int(seed), int(self.scene.seed)])
        out: list[SampledGrasp] = []
        rejected: dict[str, int] = {}
        fam_draws: dict[str, int] = {}
        budget = self.cfg.max_draws_per_candidate

        def run(family: str, want: int) -> int:
            got = used = 0
            while got < want and used < budget * want:
                g, why = self.draw(family, rng)
                used += 1
                if g is not None:
                    why = self.reject(g)
                if why:
                    key = f"{family}: {why}"
                    rejected[key] = rejected.get(key, 0) + 1
                else:
                    out.append(dataclasses.replace(g, draw=sum(fam_draws.values()) + used - 1))
                    got += 1
            fam_draws[family] = fam_draws.get(family, 0) + used
            return got

        shares = family_shares(n, self.cfg.families)
        short, spent = 0, set()
        for family, want in shares:
            got = run(family, want)
            short += want - got
            if got < want:
                spent.add(family)
        for family, _ in shares:
            if short > 0 and family not in spent:
                short -= run(family, short)
        return SampledGrasps(out, sum(fam_draws.values()), rejected, time.perf_counter() - t0, fam_draws)


def family_shares(n: int, families) -> list[tuple[str, int]]:
    """``n`` split over ``families`` ((name, weight) pairs) by weight, largest remainders first (ties in
    order); families of weight 0 get none and are left out."""
    fam = [(f, float(w)) for f, w in families if w > 0]
    total = sum(w for _, w in fam)
    exact = [n * w / total for _, w in fam]
    counts = [int(np.floor(e)) for e in exact]
    order = sorted(range(len(fam)), key=lambda k: (-(exact[k] - counts[k]), k))
    for k in order[: n - sum(counts)]:
        counts[k] += 1
    return [(f, c) for (f, _), c in zip(fam, counts, strict=True)]


def _rim_mask(points: np.ndarray, depth: float, edge: float) -> np.ndarray:
    """Which surface points lie at most ``depth`` below the object's top near them (the highest point within
    ``depth / 2`` to ``depth`` horizontally: a grid of ``depth / 2`` cells and their neighbours) or at most
    ``edge`` inside its outline (the horizontal convex hull of all the points): where a wall, a wire, a ledge or
    an edge can be pinched with the fingertips from outside."""
    xy, z = points[:, :2], points[:, 2]
    cell = 0.5 * depth
    ij = np.floor((xy - xy.min(0)) / cell).astype(int)
    top = np.full(tuple(ij.max(0) + 3), -np.inf)
    np.maximum.at(top, (ij[:, 0] + 1, ij[:, 1] + 1), z)
    local = top.copy()
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            local[1:-1, 1:-1] = np.maximum(
                local[1:-1, 1:-1], top[1 + di : top.shape[0] - 1 + di, 1 + dj : top.shape[1] - 1 + dj]
            )
    near_top = local[ij[:, 0] + 1, ij[:, 1] + 1] - z <= depth
    try:
        eq = ConvexHull(xy).equations
        near_edge = -(xy @ eq[:, :2].T + eq[:, 2]).max(axis=1) <= edge
    except QhullError:  # a degenerate outline (all points on a line): every point is on the boundary
        near_edge = np.ones(len(points), bool)
    return near_top | near_edge


def sample_grasps(scene: Scene, n: int, seed: int = 0, config: SamplingConfig | None = None) -> SampledGrasps:
    """``n`` collision-free candidate grasps of the scene's target (:class:`GraspSampler`)."""
    return GraspSampler(scene, config).sample(n, seed)


# ---------------------------------------------------------------------------- floating mode
@lru_cache(maxsize=8)
def _floating_pair(folder: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(theta_a, theta_b, transform_hand_to_base at theta_a) of the robot at the identity base: theta_a its
    home, theta_b the arm where the hand is backed off ``pregrasp_standoff`` along its approach axis."""
    robot = Robot(folder)
    theta_a = robot.theta_home.copy()
    H = robot.hand_pose(theta_a)
    H_pre = robot.metadata.transform_pregrasp_to_world(H)
    ik = solve_ik(
        robot, H_pre, hand=theta_a[robot.n_arm :], theta_init=theta_a, position_tolerance=1e-6, rotation_tolerance=1e-6
    )
    if not ik.success:
        raise SimError(f"{robot.name}: no arm configuration backs the hand off its home pose along its approach axis")
    return theta_a, ik.theta, H


def floating_plan(scene: Scene, grasp: SampledGrasp) -> tuple[Scene, GraspPlan]:
    """The candidate as a floating-mode plan: a copy of ``scene`` whose robot stands at the virtual base that
    puts its hand at the candidate, and the :class:`GraspPlan` (grasp, pre-grasp, a path of the pre-grasp
    alone) for that robot. Only for ``run_trial(..., mode="floating")``: the arm is not in that model."""
    robot = scene.robot
    theta_a, theta_b, H = _floating_pair(str(robot.folder))
    T = grasp.transform_hand_to_world
    virtual = robot.placed(T @ np.linalg.inv(H))
    n_arm = robot.n_arm
    theta, pre = theta_a.copy(), theta_b.copy()
    theta[n_arm:] = grasp.hand
    pre[n_arm:] = grasp.hand
    plan = GraspPlan(theta, pre, np.stack([pre[:n_arm], pre[:n_arm]]), virtual.hand_pose(theta))
    return dataclasses.replace(scene, robot=virtual), plan


def floating_trial(scene: Scene, grasp: SampledGrasp, config=None, strip_path=None):
    """:func:`sim.harness.run_trial` of the candidate in floating mode (:func:`floating_plan`)."""
    from sim.harness import run_trial

    virtual_scene, plan = floating_plan(scene, grasp)
    return run_trial(virtual_scene, plan, mode="floating", config=config, strip_path=strip_path)


# ---------------------------------------------------------------------------- arm mode
class _ArmContext:
    """What planning the arm for one scene needs once: the arm's collision checkers (fingers in and out) and
    the hand checker of :class:`GraspSampler` (for a re-aimed candidate)."""

    def __init__(self, scene: Scene, sampler: GraspSampler | None = None):
        obj = scene.objects[scene.target]
        geo = _object_geometry(obj.spec, obj.transform_object_to_world)
        self.chk = _arm_checker(scene, geo.hulls_object, obj.transform_object_to_world)
        self.chk_nofingers = CollisionChecker(scene.robot, margin=0.001, include_fingers=False)
        self.chk_nofingers.add_obstacles_from(self.chk)
        self.sampler = sampler or GraspSampler(scene)


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _aim(robot: Robot, grasp: SampledGrasp, y_target: np.ndarray, theta_init: np.ndarray, iterations: int = 150):
    """Arm joints that put the pair's point of the hand (hand frame ``(depth, 0, 0)``) at the pair's middle with
    the closing axis along ``y_target``, the approach free about it (5 conditions: what a 5-dof arm can meet),
    by damped least squares from ``theta_init``; None when it does not converge."""
    n = robot.n_arm
    x_c = float(grasp.params["depth"])
    mid = grasp.contacts.mean(0)
    th = np.asarray(theta_init, float).copy()
    th[n:] = grasp.hand
    lo, hi = robot.limits.lower[:n], robot.limits.upper[:n]
    frame = robot.metadata.hand_frame
    for _ in range(iterations):
        T = robot.hand_pose(th)
        a, y = T[:3, 0], T[:3, 1]
        e_p = mid - (T[:3, 3] + x_c * a)
        e_r = np.cross(y, y_target)
        if np.linalg.norm(e_p) < 1e-5 and np.linalg.norm(e_r) < 1e-4:
            return th
        J = robot.frame_jacobian(th, frame)[:, :n]
        P = np.eye(3) - np.outer(y, y)
        A = np.vstack([J[:3] - _skew(x_c * a) @ J[3:], P @ J[3:]])
        dq = A.T @ np.linalg.solve(A @ A.T + 1e-6 * np.eye(6), np.r_[e_p, e_r])
        dq *= min(1.0, 0.3 / max(np.abs(dq).max(), 1e-12))
        th[:n] = np.clip(th[:n] + dq, lo, hi)
    return None


def _reaimed(scene: Scene, grasp: SampledGrasp, ctx: _ArmContext, seed: int, max_turn_deg: float):
    """(theta, the re-aimed candidate) pairs: the candidate's pair and depth with the approach turned about the
    closing axis (both closing directions for a two-finger gripper) to where the arm reaches it, at most
    ``max_turn_deg`` from the sampled approach and within the sampler's tilt limit, the hand free."""
    robot = scene.robot
    T0 = grasp.transform_hand_to_world
    signs = (1.0, -1.0) if ctx.sampler.gripper else (1.0,)
    rng = np.random.default_rng(seed)
    starts = [robot.theta_home.copy()] + [robot.random_theta(rng) for _ in range(5)]
    found = []
    for sign in signs:
        for start in starts:
            th = _aim(robot, grasp, sign * T0[:3, 1], start)
            if th is None:
                continue
            T = robot.hand_pose(th)
            turn = float(np.degrees(np.arccos(np.clip(T[:3, 0] @ T0[:3, 0], -1.0, 1.0))))
            lo, hi = ctx.sampler.tilt_band(grasp.family)
            tilt = float(np.arccos(np.clip(-T[2, 0], -1.0, 1.0)))
            if turn > max_turn_deg or not lo - 1e-9 <= tilt <= hi + 1e-9:
                continue
            if any(np.allclose(T, f[1].transform_hand_to_world, atol=1e-3) for f in found):
                continue
            g = dataclasses.replace(grasp, transform_hand_to_world=T, params={**grasp.params, "reaimed_deg": turn})
            if not ctx.sampler.reject(g):
                found.append((th, g))
    return sorted(found, key=lambda f: f[1].params["reaimed_deg"])


def _finish(robot: Robot, ctx: _ArmContext, grasp: SampledGrasp, theta: np.ndarray, seed: int) -> GraspPlan:
    """The arm plan of a grasp whose IK is ``theta``: the pre-grasp's IK near it, the arm checks, the path."""
    T_pre = robot.metadata.transform_pregrasp_to_world(grasp.transform_hand_to_world)
    ik_pre = solve_ik(robot, T_pre, hand=grasp.hand, theta_init=theta, seed=seed)
    if not ik_pre.success or np.abs(ik_pre.theta - theta).max() > 1.0:
        raise SimError("no IK for the pre-grasp near the grasp")
    if ctx.chk_nofingers.check(theta, stop_at_first=True).in_collision:
        raise SimError("arm collides at the grasp")
    if ctx.chk.check(ik_pre.theta, stop_at_first=True).in_collision:
        raise SimError("collision at the pre-grasp")
    path = _path(robot, ctx.chk, ik_pre.theta, T_pre, grasp.hand)
    if path is None:
        raise SimError("no collision-free path from home")
    return GraspPlan(theta, ik_pre.theta, path, robot.hand_pose(theta))


def arm_plan(
    scene: Scene, grasp: SampledGrasp, seed: int = 0, context: _ArmContext | None = None, reaim_deg: float = 60.0
) -> tuple[GraspPlan, SampledGrasp]:
    """The candidate as an arm-mode :class:`GraspPlan` at the scene's base, and the candidate it plans (itself,
    or re-aimed): IK for the grasp (:func:`kinematics.solve_ik`) and the pre-grasp, the arm (fingers excluded,
    1 mm margin) free at the grasp, the whole robot free at the pre-grasp, and a collision-checked joint path
    from home (:func:`sim.ideal_grasps._path`). An antipodal candidate whose exact pose has no IK (a 5-dof arm
    reaches one approach direction per hand position) is **re-aimed**: the same pair, depth and pre-shape with
    the approach turned about the closing axis to where the arm reaches it (at most ``reaim_deg``, 0 to
    forbid; the turn is ``params["reaimed_deg"]``), the hand checked again. Raises :class:`SimError` naming the
    check that failed."""
    robot = scene.robot
    ctx = context or _ArmContext(scene)
    ik = solve_ik(robot, grasp.transform_hand_to_world, hand=grasp.hand, seed=seed)
    if ik.success:
        return _finish(robot, ctx, grasp, ik.theta, seed), grasp
    if grasp.kind != "antipodal" or reaim_deg <= 0:
        raise SimError("no IK for the grasp")
    options = _reaimed(scene, grasp, ctx, seed, reaim_deg)
    if not options:
        raise SimError(
            f"no IK for the grasp, nor with the approach turned up to {reaim_deg:g} deg about the closing axis"
        )
    reasons = []
    for theta, g in options:
        try:
            return _finish(robot, ctx, g, theta, seed), g
        except SimError as exc:
            reasons.append(str(exc))
    raise SimError(f"re-aimed about the closing axis ({len(options)} poses): {', '.join(sorted(set(reasons)))}")


# ---------------------------------------------------------------------------- best of N
@dataclass
class BestOfN:
    """Every candidate's floating trial, and the arm grasp (the first floating success with an arm plan) and
    its arm trial. ``arm_tried``: (candidate position, why it had no arm plan) for the successes passed over."""

    sampled: SampledGrasps
    floating: list = field(default_factory=list)  # TrialOutcome per candidate, in draw order
    arm: object | None = None  # the arm grasp's TrialOutcome (None: no arm grasp, or arm mode not run)
    arm_grasp: int | None = None  # position of the arm grasp in sampled.grasps
    arm_used: SampledGrasp | None = None  # the candidate the arm executed (the arm grasp, or it re-aimed)
    arm_tried: list[tuple[int, str]] = field(default_factory=list)
    floating_s: float = 0.0
    arm_s: float = 0.0

    @property
    def grasps(self) -> list[SampledGrasp]:
        return self.sampled.grasps

    @property
    def lifted(self) -> list[int]:
        return [k for k, o in enumerate(self.floating) if o.success]

    @property
    def floating_success(self) -> bool:
        return any(o.success for o in self.floating)

    @property
    def floating_robust_success(self) -> bool:
        return any(o.robust_success for o in self.floating)

    @property
    def arm_success(self) -> bool:
        return self.arm is not None and bool(self.arm.success)

    @property
    def arm_robust_success(self) -> bool:
        return self.arm is not None and bool(self.arm.robust_success)

    def arm_failure(self) -> str | None:
        """The arm mode's failure reason: the trial's, ``no_floating_success`` (no candidate lifted) or
        ``no_arm_plan`` (no lifted candidate has IK and a path); None for a success."""
        if self.arm is not None:
            return self.arm.failure_reason
        return "no_floating_success" if not self.lifted else "no_arm_plan"

    def floating_failure(self) -> str | None:
        """None when a candidate lifted, else ``no_candidate`` (none drawn) or the commonest failure reason."""
        if self.floating_success:
            return None
        if not self.floating:
            return "no_candidate"
        reasons = [o.failure_reason for o in self.floating]
        return max(sorted(set(reasons)), key=reasons.count)


def best_of_n(
    scene: Scene,
    n: int = 16,
    seed: int = 0,
    arm: bool = True,
    config: SamplingConfig | None = None,
    trial_config=None,
    reaim_deg: float = 60.0,
) -> BestOfN:
    """Sample ``n`` candidates (:func:`sample_grasps`), execute each in floating mode, then (``arm``) the
    floating successes in turn, robust ones first, until one has an arm plan (:func:`arm_plan`), executed in
    arm mode."""
    from sim.harness import run_trial

    sampler = GraspSampler(scene, config)
    sampled = sampler.sample(n, seed)
    res = BestOfN(sampled)
    t0 = time.perf_counter()
    res.floating = [floating_trial(scene, g, trial_config) for g in sampled.grasps]
    res.floating_s = time.perf_counter() - t0
    if not arm:
        return res
    t0 = time.perf_counter()
    order = sorted(
        res.lifted, key=lambda k: (not res.floating[k].robust_success, not res.floating[k].strict_success, k)
    )
    ctx = _ArmContext(scene, sampler) if order else None
    for k in order:
        try:
            plan, used = arm_plan(scene, sampled.grasps[k], seed=k, context=ctx, reaim_deg=reaim_deg)
        except SimError as exc:
            res.arm_tried.append((k, str(exc)))
            continue
        res.arm_grasp, res.arm_used = k, used
        res.arm = run_trial(scene, plan, mode="arm", config=trial_config)
        break
    res.arm_s = time.perf_counter() - t0
    return res
