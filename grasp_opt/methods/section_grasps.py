"""Top-down grasps of an object given as surface points: a small geometric search over pinch and tripod
grasps (world frame, m, rad; the support plane horizontal at ``support_z``).

The same rule serves the harness's best-case grasps from ground truth (:mod:`sim.ideal_grasps`, the true
surface) and the planner's ``geometric`` method (:mod:`grasp_opt.methods.geometric`, the observed target
completed down to the support); the gap between the two is what perception costs. It uses no class name.

1. **Hand.** :func:`kinematics.hand_table`: the hand's geometry sampled along its closing, its maximal
   opening; a tripod table for a hand with one spread dof and three or more fingertips.
2. **Sections.** Approach straight down (approach = -z). The closing axis turns about z in 15 degree
   steps. Across each closing axis the object's points in the band of the fingers (the hand's lateral
   extent, centred on the centre of mass) give a cross-section; its occupied intervals along the closing
   axis give the hand centre positions: the middle of the whole section (an enclosing grasp across the
   object) and the middle of every interval (an edge or rim grasp: one finger outside the edge, the
   other inside, as a real BarrettHand takes a plate by its rim). The section at a contact level holds the
   points a finger descending to it would meet; for an object whose least width exceeds the hand's opening
   the levels go up to its top in 5 mm steps (else 1 cm steps to mid-height), so that a raised rim stands
   apart from the low middle inside it. Hand centre heights are searched in 1 cm steps, with the pre-shape
   either fully ``open`` or fitted (the most closed pre-shape whose fingertip gap is the section width plus
   2 cm on each side). An enclosing section wider than ``TRIPOD_WIDTH`` x the hand's opening is taken with
   the tripod table where the hand has one, with the pinch only where the tripod finds no valid pose;
   narrower sections and every edge or rim span are pinched. (Measured on the calibration scenes,
   wam_barrett floating: the tripod on every enclosing span lifted plate bundles, medium plates and helmets
   the pinch dropped but lost small bowls, a ball and a medium plate the pinch lifted; at 0.5 x the opening
   it took a 15 cm section of a ski boot and lost it. The 0.6 threshold was chosen on those same scenes.)
3. **Checks.** The hand at its pre-shape, swept along the straight approach from the pre-grasp
   (``standoff`` back along the approach) to the grasp, keeps 3 mm from the points and the support. Each
   closing dof then closes alone until its finger first comes within 2 mm of a point (a kinematic closure
   on the samples); it must touch the object before its limit and before touching the support, and the
   contacts must lie on both sides of the hand.
4. **Choice.** The score (lower is better) is the torque arm (horizontal distance from the centre of mass
   to the middle of the two sides' contacts; for the tripod, to the contacts' centroid) plus half the
   distance of the contact height from its target (just below the widest section and at most mid-height,
   never lower than the fingertip radius + 4 mm above the support), plus a quarter of the gripped width
   and 0.3 x the gap between the palm and the object's top (the palm close to the object cages it), plus
   0.01 for a fully open pre-shape where a fitted one exists, plus, where the caller gives a ``face_weight``, that
   weight times the angle (rad) by which a pinch's closing axis turns from the nearer of the horizontal principal
   axes of the object's points (:func:`footprint_axes`, :func:`face_misalignment`: a box's faces; 0 by default and
   for the tripod). The antipodal excess (rad, summed over the
   contacts, by which each contact's inward surface normal leaves atan(friction) + 5 deg of the line to the
   other side's contacts) is reported but weighted 0: weighted 0.2 it lost 3 of 6 ski boots for 1 of 6
   bowls (wam_barrett, floating). :meth:`SectionGrasp.lift_capacity` (:func:`lift_capacity`) says whether the
   contacts can carry the object up at all; the rule does not use it, ``geometric`` drops the grasps it fails.

The arm is not checked here: inverse kinematics, the arm's collisions and the path are the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.spatial import cKDTree

from grasp_opt.jit import compiled
from grasp_opt.perception.point_groups import PointGroups, point_groups
from grasp_opt.perception.proximity import Proximity, any_below, first_touch, sweep_blocked
from kinematics import HandTable, Robot, hand_table
from kinematics.closing_table import TIP_AHEAD

__all__ = [
    "PointObject",
    "SectionGrasp",
    "evaluate_pose",
    "face_misalignment",
    "fitted_index",
    "footprint_axes",
    "footprint_rectangle_axes",
    "least_width",
    "lift_capacity",
    "lift_normal",
    "pinch_contacts",
    "prepare",
    "section_grasps",
]

CONTACT_TOL = 0.002  # m: a finger point this close to an object point touches it
CLEARANCE = 0.003  # m kept from object and table during the approach
FIT_MARGIN = 0.02  # m per side between the section and the fitted pre-shape's fingertips
YAW_STEP_DEG = 15.0
HEIGHT_STEP = 0.01  # m between the hand-centre heights searched
WIDTH_WEIGHT = 0.25  # score per m of gripped width: across the narrowest extent
HEIGHTS_KEPT = 3  # valid hand heights kept per span and pre-shape (the lowest ones)
NORMAL_RADIUS = 0.006  # m: object samples around a contact that give its surface normal
CONE_SLACK_DEG = 5.0  # added to the friction cone's half angle atan(friction) in the antipodal test
ANTIPODAL_WEIGHT = 0.0  # score per rad of antipodal excess (measured: 0.2 did worse; see the docstring)
PALM_WEIGHT = 0.3  # score per m between the palm face and the object's top: cage it, do not pinch from afar
TRIPOD_WIDTH = 0.6  # enclosing sections wider than this fraction of the opening are taken by the tripod
RIM_LEVEL_STEP = 0.005  # m between contact levels on an object too wide to enclose
RIM_LEVELS = 10  # at most this many of them
TRIPOD_PREFIX = "tripod "  # a tripod grasp's ``preshape``: "tripod open", "tripod fitted"
OPEN_WEIGHT = 0.01  # score added to a fully open pre-shape where a fitted one exists (its fingers swing further)


@dataclass(frozen=True)
class PointObject:
    """An object as surface points ``(N, 3)`` (world, m) and its centre of mass (world); their k-d tree and their
    grid of :data:`CLEARANCE` cells (the checks' proximity tests, :mod:`grasp_opt.perception.proximity`) are made
    on first use."""

    points_world: np.ndarray
    com_world: np.ndarray

    @classmethod
    def from_points(cls, points_world: np.ndarray, com_world: np.ndarray | None = None) -> PointObject:
        """``com_world`` defaults to the points' centroid."""
        p = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)
        com = p.mean(0) if com_world is None else np.asarray(com_world, dtype=np.float64)
        return cls(p, com)

    def moved(self, offset_world: np.ndarray) -> PointObject:
        """The object translated by ``offset_world`` (m), points and centre of mass."""
        return PointObject.from_points(self.points_world + offset_world, self.com_world + offset_world)

    @cached_property
    def tree(self) -> cKDTree:
        """The points' k-d tree (the surface normals at the contacts)."""
        return cKDTree(self.points_world)

    @cached_property
    def lift_normals(self) -> dict:
        """:func:`lift_normal` of each (contact, touching points) pair asked for so far, by their bytes: the grasps
        of one search share many contacts."""
        return {}

    @cached_property
    def proximity(self) -> Proximity:
        """The points' :class:`~grasp_opt.perception.proximity.Proximity` grid (the approach sweep and the closure)."""
        return Proximity.build(self.points_world, max(CLEARANCE, CONTACT_TOL))


@dataclass(frozen=True)
class SectionGrasp:
    """One top-down grasp of a section (world frame, m, rad); lower ``score`` is better (see the module
    docstring)."""

    score: float
    T: np.ndarray  # hand to world
    hand_values: np.ndarray
    kind: str
    width: float
    contact_height: float
    torque_arm: float
    preshape: str
    # what the antipodal excess is computed from, on first use: the object (in the rule's frame, support at z = 0),
    # each finger's contact and the mean of its touching points there, the contacts' sides, the cone's half angle
    excess_inputs: tuple = field(repr=False, compare=False)

    @property
    def tripod(self) -> bool:
        """Whether the tripod's pre-shape takes this grasp (its ``preshape`` is prefixed ``TRIPOD_PREFIX``)."""
        return self.preshape.startswith(TRIPOD_PREFIX)

    @cached_property
    def antipodal_excess(self) -> float:
        """The antipodal excess (rad, see the module docstring): how far the squeeze leaves the friction cones."""
        return _excess_of(*self.excess_inputs)

    def lift_capacity(self, friction: float) -> float:
        """The upward force the contacts can carry per unit of squeeze (:func:`lift_capacity`), with the object's
        surface normals at them (:func:`lift_normal`) and the friction coefficient ``friction``."""
        geo, contacts, touching = self.excess_inputs[:3]
        cache = geo.lift_normals
        normals = []
        for h, f in zip(contacts, touching, strict=True):
            key = (h.tobytes(), f.tobytes())
            if key not in cache:
                cache[key] = lift_normal(geo, h, f)
            normals.append(cache[key])
        return lift_capacity(np.array(normals), friction)


def _hand_frame(approach: np.ndarray, closing: np.ndarray, centre: np.ndarray) -> np.ndarray:
    a, c = approach, closing
    T = np.eye(4)
    T[:3, 0] = a
    T[:3, 1] = c
    T[:3, 2] = (a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2], a[0] * c[1] - a[1] * c[0])  # a x c
    T[:3, 3] = centre
    return T


def _fitted_index(cap: HandTable, width: float) -> int:
    """Most closed table row whose fingertip gap still exceeds ``width`` + 2 * FIT_MARGIN (0: fully open)."""
    need = width + 2 * FIT_MARGIN
    ok = np.where((cap.tip_gap >= need) & (cap.tip_depth >= cap.palm_face + TIP_AHEAD))[0]
    if len(ok) == 0:
        return 0
    # the first run of rows from open that keep the gap: the last row of it
    run_end = ok[0]
    for j in ok[1:]:
        if j != run_end + 1:
            break
        run_end = j
    return int(run_end) if ok[0] == 0 or run_end >= ok[0] else 0


_SWEEP: dict[tuple[int, int], tuple[HandTable, np.ndarray, PointGroups]] = {}


def _sweep_points(cap: HandTable, j0: int) -> tuple[np.ndarray, PointGroups]:
    """The hand's points at pre-shape row ``j0`` (palm, then each finger; hand frame) and their groups, made once
    per table and row."""
    hit = _SWEEP.get((id(cap), j0))
    if hit is not None and hit[0] is cap:
        return hit[1], hit[2]
    tables = [cap.static_points] + [cap.finger_points[k] for k in cap.finger_points]
    hand0 = np.vstack([cap.static_points] + [table[j0] for table in tables[1:]])
    parts = [point_groups(cap.static_points)] + [point_groups(table).row(j0) for table in tables[1:]]
    groups = PointGroups.concatenate(parts, [len(cap.static_points)] + [table.shape[1] for table in tables[1:]])
    if len(_SWEEP) > 1024:
        _SWEEP.clear()
    _SWEEP[(id(cap), j0)] = (cap, hand0, groups)
    return hand0, groups


def _evaluate(cap: HandTable, geo: PointObject, T: np.ndarray, j0: int, standoff: float):
    """Approach sweep and kinematic closure of a hand pose ``T`` with pre-shape row ``j0``.

    Returns ``(contacts (n, 3), touching (n, 3))``, one per finger (the mean of the object points each finger
    first touches and of its touching points; world), or None when a check fails.
    """
    R, t = T[:3, :3], T[:3, 3]
    hand0, groups = _sweep_points(cap, j0)
    shifts = np.linspace(standoff, 0.0, 6)  # the hand along the approach, from the pre-grasp to the grasp
    if sweep_blocked(geo.proximity, hand0, groups, R, t, shifts, CLEARANCE, CLEARANCE):
        return None
    contacts, touching = [], []
    for table in cap.finger_points.values():
        groups = point_groups(table)
        row, hit, finger = first_touch(geo.proximity, table, R, t, j0, CONTACT_TOL, groups)
        if row < 0:
            return None
        if row > j0 and any_below(table, groups, R, t, j0, row, 0.0):
            return None  # the finger reaches the table before the object
        contacts.append(hit)
        touching.append(finger)
    return np.array(contacts), np.array(touching)


def _surface_normal(geo: PointObject, p: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """Outward normal of the object's surface at ``p`` (least-variance direction of the samples within
    6 mm), turned towards ``towards`` (the touching finger, which is outside the object)."""
    near = geo.points_world[geo.tree.query_ball_point(p, NORMAL_RADIUS)]
    if len(near) < 3:
        n = towards - p
    else:
        w, v = np.linalg.eigh(np.cov((near - near.mean(0)).T))
        n = v[:, 0]
    n = n / (np.linalg.norm(n) or 1.0)
    return n if n @ (towards - p) >= 0 else -n


#: Heights (m) below a contact at which :func:`lift_normal` reads the surface's extent towards the finger, and the
#: half thickness (m) of each height's slice and of the vertical strip through the contact.
LIFT_PROFILE_DEPTHS = (0.0, 0.003, 0.006, 0.009, 0.012)
LIFT_SLICE_HALF = 0.0015
LIFT_STRIP_HALF = 0.004


def lift_normal(geo: PointObject, p: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """The outward normal (world, unit) of the surface that carries the finger touching ``geo`` at ``p`` (from
    ``towards``, the finger's touching points) when the hand lifts, read from the object's profile below the
    contact: in the vertical strip through ``p`` towards the finger (``LIFT_STRIP_HALF`` across it), the
    object's extent towards the finger at each height of ``LIFT_PROFILE_DEPTHS`` below ``p``; the least-squares
    slope ``s`` of that extent against the depth gives the normal's elevation, ``atan(s)`` (a wall: 0; a surface
    reaching further out below, facing up: positive). The profile below, not the samples round the first touch:
    at a convex edge (a box's or a plate's top edge) those hold both faces and rise halfway between them, where the
    fingertip presses on the face below. The direction towards the finger is the level part of the samples' own
    normal (:func:`_surface_normal`), or of the line to the finger where that normal is within 6 degrees of
    vertical; a finger touching from straight above, or a profile of fewer than 3 heights, gives the samples' own
    normal."""
    p = np.asarray(p, dtype=np.float64)
    n0 = _surface_normal(geo, p, towards)
    h = n0[:2] if np.linalg.norm(n0[:2]) > 0.1 else (np.asarray(towards, dtype=np.float64) - p)[:2]
    if np.linalg.norm(h) < 1e-6:
        return n0
    h = h / np.linalg.norm(h)
    near = geo.points_world[geo.tree.query_ball_point(p, 0.02)] - p
    if len(near) < 3:
        return n0
    across = np.abs(near[:, 0] * -h[1] + near[:, 1] * h[0]) <= LIFT_STRIP_HALF
    out = near[across, 0] * h[0] + near[across, 1] * h[1]
    z = near[across, 2]
    depths, extents = [], []
    for d in LIFT_PROFILE_DEPTHS:
        m = np.abs(z + d) <= LIFT_SLICE_HALF
        if m.any():
            depths.append(d)
            extents.append(float(out[m].max()))
    if len(depths) < 3:
        return n0
    d, e = np.array(depths), np.array(extents)
    slope = float(((d - d.mean()) @ (e - e.mean())) / ((d - d.mean()) @ (d - d.mean())))
    phi = np.arctan(slope)
    return np.array([np.cos(phi) * h[0], np.cos(phi) * h[1], np.sin(phi)])


def _excess_of(geo: PointObject, contacts: np.ndarray, touching: np.ndarray, side: np.ndarray, cone: float) -> float:
    """The antipodal excess of ``contacts`` (each with the mean of the finger points touching there, ``touching``)
    on the sides ``side`` of the hand, with the surface normals of ``geo`` at them."""
    normals = np.array([_surface_normal(geo, h, f) for h, f in zip(contacts, touching, strict=True)])
    return _antipodal_excess(contacts, normals, side, cone)


def _antipodal_excess(contacts: np.ndarray, normals: np.ndarray, side: np.ndarray, cone: float) -> float:
    """How far (rad, summed over the contacts) the squeeze leaves the friction cones: each contact should push
    along the line to the other side's contacts within ``cone`` (half angle, rad) of its inward surface
    normal, so the squeeze holds instead of popping the object out (a fingertip on a rim's top, a bowl's
    sloped wall squeezed from outside). 0 for an antipodal grasp."""
    excess = 0.0
    for i in range(len(contacts)):
        other = contacts[np.sign(side) != np.sign(side[i])].mean(0)
        line = other - contacts[i]
        line /= np.linalg.norm(line) or 1.0
        angle = float(np.arccos(np.clip(-normals[i] @ line, -1.0, 1.0)))
        excess += max(0.0, angle - cone)
    return excess


def lift_capacity(normals_outward: np.ndarray, friction: float) -> float:
    """The largest upward force the contacts can carry for a unit squeeze of each (N per N): each finger presses
    along its contact's inward normal, and friction (coefficient ``friction``) adds at most ``friction`` times the
    press along the surface, so a contact whose outward normal ``n`` (unit, world, z up) rises at elevation phi
    carries at most ``friction * cos(phi) - sin(phi)``: negative on a surface facing up more steeply than the
    friction angle (a dome's shoulder, a bowl's wall squeezed from outside), where the squeeze pushes the object
    down and the fingertips slide up. Summed over the contacts; a grasp with a capacity of 0 or less cannot lift
    anything, however hard it squeezes."""
    n = np.asarray(normals_outward, dtype=np.float64).reshape(-1, 3)
    nz = np.clip(n[:, 2], -1.0, 1.0)
    return float(np.sum(friction * np.sqrt(1.0 - nz**2) - nz))


def footprint_axes(points_world: np.ndarray) -> np.ndarray:
    """``(2, 2)``: the horizontal principal axes of world points (columns, unit, in the xy plane; the axis of least
    spread first): the directions of a box's faces seen from above. Identity for fewer than 3 points."""
    xy = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)[:, :2]
    if len(xy) < 3:
        return np.eye(2)
    xy = xy - xy.mean(0)
    return np.linalg.eigh(xy.T @ xy)[1]


def footprint_rectangle_axes(points_world: np.ndarray, step_deg: float = 1.0) -> np.ndarray:
    """``(2, 2)``: the sides' directions (columns, unit, in the xy plane; the shorter side's first) of the least-area
    rectangle holding the world points' horizontal footprint, over directions ``step_deg`` apart: a box's faces seen
    from above, from points seen on one side of it (its top face and near walls hold its corners, where their
    principal axes follow how much of each wall was seen). Identity for fewer than 3 points."""
    xy = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)[:, :2]
    if len(xy) < 3:
        return np.eye(2)
    if not (np.isfinite(step_deg) and 0.0 < step_deg <= 45.0):
        raise ValueError(f"step_deg must be an angle in (0, 45] degrees; got {step_deg!r}")
    t = np.radians(np.arange(0.0, 90.0, step_deg))
    d = np.stack([np.cos(t), np.sin(t)])  # (2, K): one side's direction; the other is d turned a quarter
    e = np.stack([-np.sin(t), np.cos(t)])
    along, across = np.ptp(xy @ d, axis=0), np.ptp(xy @ e, axis=0)
    k = int(np.argmin(along * across))
    first, second = (d[:, k], e[:, k]) if along[k] <= across[k] else (e[:, k], d[:, k])
    return np.stack([first, second], axis=1)


def face_misalignment(closing_world: np.ndarray, axes: np.ndarray) -> float:
    """The angle (rad, 0 to pi/4) from a closing axis (world; its horizontal part) to the nearer of the two
    ``axes`` (:func:`footprint_axes`), either sense; 0 for a vertical closing axis."""
    c = np.asarray(closing_world, dtype=np.float64)[:2]
    n = float(np.linalg.norm(c))
    if n < 1e-9:
        return 0.0
    cos = np.abs(np.asarray(axes, dtype=np.float64).T @ (c / n))
    return float(np.arccos(min(1.0, float(cos.max()))))


def least_width(points: np.ndarray) -> float:
    """Least horizontal caliper width of world points (m), over directions 2 degrees apart."""
    angles = np.radians(np.arange(0.0, 180.0, 2.0))
    directions = np.ascontiguousarray(np.stack([np.cos(angles), np.sin(angles)], axis=1))
    return float(_least_width(np.ascontiguousarray(points[:, :2], dtype=np.float64), directions))


@compiled
def _least_width(xy, directions):
    """The least over ``directions`` ``(D, 2)`` of the extent of ``xy`` ``(N, 2)`` along it (inf for no points)."""
    best = np.inf
    for d in range(directions.shape[0]):
        cx, cy = directions[d, 0], directions[d, 1]
        lo, hi = np.inf, -np.inf
        for i in range(xy.shape[0]):
            u = xy[i, 0] * cx + xy[i, 1] * cy
            lo = min(lo, u)
            hi = max(hi, u)
        best = min(best, hi - lo)
    return best


@compiled
def _level_widths(us, zs, levels, half, step):
    """Per height of ``levels`` (``step`` m apart): the extent of ``us`` over the points with ``|zs - level| < half``
    (0 for none)."""
    n_levels = levels.shape[0]
    lo, hi = np.full(n_levels, np.inf), np.full(n_levels, -np.inf)
    for i in range(us.shape[0]):
        z = zs[i]
        k0 = max(int(np.floor((z - half - levels[0]) / step)) - 1, 0)  # the levels near z, and one more each side:
        k1 = min(int(np.floor((z + half - levels[0]) / step)) + 2, n_levels)  # the test below decides
        for k in range(k0, k1):
            if abs(z - levels[k]) < half:
                lo[k] = min(lo[k], us[i])
                hi[k] = max(hi[k], us[i])
    out = np.zeros(n_levels)
    for k in range(n_levels):
        if hi[k] >= lo[k]:
            out[k] = hi[k] - lo[k]
    return out


def _spans(geo: PointObject, cap: HandTable, band: float, z_floor: float):
    """Sections a top-down pinch can take: ``(level, closing axis, lo, hi, kind, section)`` (the section's points:
    :func:`_members`).

    Per closing axis (15 degree steps about z) and per contact level (from the lowest the fingertips may go,
    in 1 cm steps up to mid-height; for an object whose least width exceeds the hand's opening, which only a
    rim or an edge grasp can take, in 5 mm steps up to the top less the fingertip radius), the object's points
    in the fingers' lateral band that a finger descending to that level would meet (those above it, less the
    fingertip radius and the clearance) are split into occupied intervals along the closing axis, where the
    free space between them fits a finger.
    The whole section is an ``enclose`` span; with several intervals, or one wider than the hand opens,
    every interval is also an ``edge`` span (a rim, a wall, an edge). Duplicates (to 5 mm) are dropped."""
    P = geo.points_world
    a = np.array([0.0, 0.0, -1.0])
    r_f = cap.fingertip_radius
    z_bottom, z_top = float(max(P[:, 2].min(), 0.0)), float(P[:, 2].max())
    contact_levels = np.arange(z_floor, max(z_floor, 0.5 * (z_bottom + z_top)) + 1e-9, 0.01)[:4]
    rel = P - geo.com_world
    if least_width(P) > cap.max_opening:  # nothing to enclose: rims and edges up to the top, in 5 mm steps
        contact_levels = np.arange(z_floor, max(z_floor, z_top - r_f) + 1e-9, RIM_LEVEL_STEP)[:RIM_LEVELS]
    gap = 2 * r_f + 2 * CLEARANCE + 0.004
    for psi in np.radians(np.arange(0.0, 180.0, YAW_STEP_DEG)):
        c = np.array([np.cos(psi), np.sin(psi), 0.0])
        lat = np.cross(a, c)
        band_idx = np.flatnonzero(np.abs(rel @ lat) <= band)
        u_band, z_band = rel[band_idx] @ c, np.ascontiguousarray(P[band_idx, 2])
        seen = set()
        for level, zc in enumerate(contact_levels):
            low = zc - r_f - CLEARANCE  # the points a finger descending to the level would meet: z >= low
            los, his = _band_intervals(u_band, z_band, low, gap)
            if len(los) == 0:
                continue
            spans = [(los[0], his[-1], "enclose")]
            if len(los) > 1 or (his[0] - los[0]) > cap.max_opening:
                spans += [(lo, hi, "edge") for lo, hi in zip(los, his, strict=True)]
            for lo, hi, kind in spans:
                key = (round(lo / 0.005), round(hi / 0.005))
                if key in seen:
                    continue
                seen.add(key)
                yield level, c, float(lo), float(hi), kind, (u_band, z_band, low)


def _members(section: tuple, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """``u`` and ``z`` of the points of a span ``lo`` to ``hi`` of the section ``(u, z of the band, low)``."""
    u, z, low = section
    m = (z >= low) & (u >= lo - 1e-9) & (u <= hi + 1e-9)
    return u[m], z[m]


@compiled
def _band_intervals(u, z, low, gap):
    """The occupied intervals ``(los, his)`` along ``u`` of the points with ``z >= low``, split where the free space
    between two consecutive coordinates exceeds ``gap``: the coordinates' extremes per bin of ``gap`` / 2.5
    (consecutive coordinates farther apart than ``gap`` have an empty bin between them; nearer ones never do and
    are within 0.8 ``gap``), so the edges are the points' own coordinates, as when sorting them."""
    lo_all, hi_all, n = np.inf, -np.inf, 0
    for i in range(u.shape[0]):
        if z[i] >= low:
            lo_all = min(lo_all, u[i])
            hi_all = max(hi_all, u[i])
            n += 1
    if n == 0:
        return np.zeros(0), np.zeros(0)
    width = gap / 2.5
    n_bins = int((hi_all - lo_all) / width) + 1
    bin_lo, bin_hi = np.full(n_bins, np.inf), np.full(n_bins, -np.inf)
    for i in range(u.shape[0]):
        if z[i] >= low:
            b = min(int((u[i] - lo_all) / width), n_bins - 1)
            bin_lo[b] = min(bin_lo[b], u[i])
            bin_hi[b] = max(bin_hi[b], u[i])
    los, his = np.empty(n_bins), np.empty(n_bins)
    k, start, last, prev = 0, bin_lo[0], bin_hi[0], 0
    for b in range(1, n_bins):
        if bin_hi[b] < bin_lo[b]:
            continue  # empty
        if b - prev > 1 and bin_lo[b] - last > gap:
            los[k], his[k] = start, last
            k += 1
            start = bin_lo[b]
        last, prev = bin_hi[b], b
    los[k], his[k] = start, last
    return los[: k + 1].copy(), his[: k + 1].copy()


def _candidates(
    robot: Robot,
    geo: PointObject,
    cap: HandTable,
    friction: float,
    max_sections: int | None,
    report: dict,
    tripod_geo: PointObject | None = None,
    rim_contact_depth: float | None = None,
    width_slack: float = 0.0,
    face_weight: float = 0.0,
    face_axes: np.ndarray | None = None,
) -> list[SectionGrasp]:
    cone = np.arctan(friction) + np.radians(CONE_SLACK_DEG)
    meta = robot.metadata
    P = geo.points_world
    z_top = float(P[:, 2].max())
    z_bottom = float(max(P[:, 2].min(), 0.0))
    r_f = cap.fingertip_radius
    band = float(max(abs(meta.enclosed_volume.lateral[0]), abs(meta.enclosed_volume.lateral[1])))
    band = max(band, r_f + 0.005)
    z_floor = z_bottom + r_f + 0.004
    tripod = hand_table(robot, tripod=True)
    tables = [cap] if tripod is None else [cap, tripod]
    out = []
    spans = [s for s in _spans(geo, cap, band, z_floor) if s[3] - s[2] <= cap.max_opening]
    axes = footprint_axes(P) if face_axes is None else np.asarray(face_axes, dtype=np.float64)
    # level by level over every closing axis, so that a budget cut keeps every direction's low sections
    spans.sort(key=lambda s: s[0])
    report["sections"] = len(spans)
    if max_sections is not None:
        spans = spans[:max_sections]
    report["sections_searched"] = len(spans)
    for _, c, lo, hi, kind, section in spans:
        us, zs = _members(section, lo, hi)
        width = hi - lo
        # width of the section per height: the widest section and the target contact height
        levels = np.arange(z_bottom, z_top + 1e-9, 0.005)
        w_lv = _level_widths(us, zs, levels, 0.004, 0.005)
        if rim_contact_depth is None:
            wide = levels[w_lv >= 0.98 * w_lv.max()]
            z_target = max(z_floor, min(float(np.mean(wide)) - 0.01, 0.5 * (z_bottom + z_top)))
        else:
            z_target = max(z_floor, z_top - rim_contact_depth)
        centre_xy = geo.com_world + c * (lo + hi) / 2
        # a wide section is enclosed by the tripod (the pinch where the tripod finds nothing); the rest pinched
        wide_span = kind == "enclose" and width > TRIPOD_WIDTH * cap.max_opening
        for tab in sorted(tables, key=lambda t: t.tripod != wide_span):
            if tab.tripod and not wide_span:
                continue
            if width > tab.max_opening:
                continue
            on = tripod_geo if tab.tripod and tripod_geo is not None else geo
            slack = 0.0 if tab.tripod else width_slack
            face = 0.0 if tab.tripod or face_weight == 0.0 else face_weight * face_misalignment(c, axes)
            found = _table_candidates(
                tab,
                on,
                c,
                kind,
                width,
                centre_xy,
                z_floor,
                z_top,
                z_bottom,
                z_target,
                cone,
                meta.pregrasp_standoff,
                slack,
                face,
            )
            out += found
            if found:
                break
    out.sort(key=lambda k: k.score)
    return out


def _table_candidates(
    cap: HandTable,
    geo: PointObject,
    c,
    kind,
    width,
    centre_xy,
    z_floor,
    z_top,
    z_bottom,
    z_target,
    cone,
    standoff,
    width_slack: float = 0.0,
    face_cost: float = 0.0,
) -> list[SectionGrasp]:
    """The valid hand heights over one span with the pre-shapes of one hand table (pinch or tripod); a pre-shape whose
    fingertips open less than the span's width plus the clearance and ``width_slack`` (m) each side is not tried.
    ``face_cost`` is added to every score (the span's closing axis off the object's faces)."""
    a = np.array([0.0, 0.0, -1.0])
    out = []
    fit = _fitted_index(cap, width)
    prefix = TRIPOD_PREFIX if cap.tripod else ""
    for pre_name, j0 in (("fitted", fit), ("open", 0)) if fit > 0 else (("open", 0),):
        if cap.tip_gap[j0] < width + 2 * (CLEARANCE + width_slack):
            continue
        reach = float(cap.tip_depth[j0:].max())  # deepest the fingertips go while closing from j0
        # hand centre heights: the fingertips' deepest reach from 3 cm below the table clearance to 2 cm above
        # the object's top (the closure check rejects what hits the table first)
        z_hand = np.arange(z_floor + reach - 0.03, z_top + reach + 0.02, HEIGHT_STEP)
        valid = 0
        for zh in z_hand:
            if valid >= HEIGHTS_KEPT:
                break  # higher hands only add palm gap and lift the contacts further from their target
            T = _hand_frame(a, c, np.array([centre_xy[0], centre_xy[1], zh]))
            found = _evaluate(cap, geo, T, j0, standoff)
            if found is None:
                continue
            contacts, touching = found
            side = (contacts - T[:3, 3]) @ c
            if not (side.max() > 0 and side.min() < 0):
                continue
            if cap.tripod:  # three fingers at equal angles press with equal forces: their centroid
                mid = contacts.mean(0)
            else:  # one side against the other: fingers 1 and 2 share the load of finger 3
                mid = (contacts[side > 0].mean(0) + contacts[side < 0].mean(0)) / 2
            arm = float(np.linalg.norm((mid - geo.com_world)[:2]))
            zc = float(mid[2])
            palm_gap = max(0.0, float(zh - cap.palm_face) - z_top)  # palm face above the object's top
            score = arm + 0.5 * abs(zc - z_target) + WIDTH_WEIGHT * width + PALM_WEIGHT * palm_gap + face_cost
            excess_inputs = (geo, contacts, touching, side, cone)
            if ANTIPODAL_WEIGHT != 0.0:  # weighted 0, the excess is computed only where it is asked for
                score += ANTIPODAL_WEIGHT * _excess_of(*excess_inputs)
            if pre_name == "open" and fit > 0:
                score += OPEN_WEIGHT
            grasp = SectionGrasp(
                score,
                T,
                cap.values[j0].copy(),
                kind,
                float(width),
                zc - z_bottom,
                arm,
                prefix + pre_name,
                excess_inputs,
            )
            valid += 1
            out.append(grasp)
    return out


def prepare(robot: Robot) -> None:
    """Build ``robot``'s hand tables and their point groups now (both are kept per robot folder), so that the first
    section search does not."""
    for tripod in (False, True):
        cap = hand_table(robot, tripod=tripod)
        if cap is not None:
            for j0 in sorted({0, *(_fitted_index(cap, w) for w in np.arange(0.0, cap.max_opening, 0.005))}):
                _sweep_points(cap, j0)


def section_grasps(
    robot: Robot,
    obj: PointObject,
    friction: float = 0.5,
    support_z: float = 0.0,
    max_sections: int | None = None,
    report: dict | None = None,
    tripod_obj: PointObject | None = None,
    rim_contact_depth: float | None = None,
    width_slack: float = 0.0,
    face_weight: float = 0.0,
    face_axes: np.ndarray | None = None,
) -> list[SectionGrasp]:
    """Every top-down grasp of ``obj`` that passes the hand's checks (module docstring), best first.

    ``width_slack`` (m, >= 0) is kept free each side of a pinched section beyond the approach clearance: a pinch
    pre-shape whose fingertips open less than the section's width plus twice the clearance and the slack does not
    take it (the tripod's enclosures are not affected). An observed section is only as wide as the sensor saw it; the
    harness's ideal grasps on the true surface keep 0.

    ``face_weight`` (score per rad, >= 0) is added to a pinch's score for each radian its closing axis turns from the
    nearer horizontal principal axis of ``obj``'s points (:func:`face_misalignment`): a parallel jaw's pads on a box's
    faces rather than across a corner (the tripod's enclosures are not affected; 0, the default, leaves the order).
    ``face_axes`` ``(2, 2)`` (horizontal unit columns, world), where given, replaces those principal axes (e.g.
    :func:`footprint_rectangle_axes` of the points the sensor saw).

    ``rim_contact_depth`` (m), where given, replaces the target contact height by the object's top less it (never
    below the fingertip clearance): contacts just under the rim of an object open at the top, whose completion down
    to the support hides the flare of its wall.

    ``tripod_obj``, where given, is the object the tripod's poses are checked and scored on (the sections, their
    spans and every pinch stay ``obj``'s): e.g. ``obj`` with a robust top, for a hand that encloses from above.

    ``support_z``: the height of the horizontal support plane (world, m) the object stands on; the hand's
    transforms are in the world frame. ``max_sections``: the search's budget, a count of sections that fit
    the hand's opening, taken contact level by contact level over every closing axis (None: all, as the
    harness's ideal grasps do). ``report``, when given, receives ``sections`` (how many fit) and
    ``sections_searched``. Empty when no section fits the hand or every pose fails a check."""
    if max_sections is not None and (isinstance(max_sections, bool) or int(max_sections) < 1):
        raise ValueError(f"max_sections must be a positive count of sections or None; got {max_sections!r}")
    if not (np.isfinite(width_slack) and width_slack >= 0.0):
        raise ValueError(f"width_slack must be a distance >= 0 in metres; got {width_slack!r}")
    if not (np.isfinite(face_weight) and face_weight >= 0.0):
        raise ValueError(f"face_weight must be a score per radian >= 0; got {face_weight!r}")
    if face_axes is not None and np.asarray(face_axes).shape != (2, 2):
        raise ValueError(f"face_axes must be two horizontal axes as the columns of a (2, 2) array; got {face_axes!r}")
    report = {} if report is None else report
    if support_z != 0.0:  # the rule's support is z = 0: shift the object down, the grasps back up
        shift = np.array([0.0, 0.0, support_z])
        moved_tripod = None if tripod_obj is None else tripod_obj.moved(-shift)
        out = _candidates(
            robot,
            obj.moved(-shift),
            hand_table(robot),
            friction,
            max_sections,
            report,
            moved_tripod,
            rim_contact_depth,
            width_slack,
            face_weight,
            face_axes,
        )
        for g in out:
            g.T[2, 3] += support_z
        return out
    return _candidates(
        robot,
        obj,
        hand_table(robot),
        friction,
        max_sections,
        report,
        tripod_obj,
        rim_contact_depth,
        width_slack,
        face_weight,
        face_axes,
    )


#: The hand checks of one pose (:func:`_evaluate`) and the fitted pre-shape's row (:func:`_fitted_index`), for the
#: other families that share them (:mod:`grasp_opt.methods.side_grasps`, :mod:`grasp_opt.methods.wall_grasps`).
evaluate_pose = _evaluate
fitted_index = _fitted_index


def pinch_contacts(cap: HandTable, geo: PointObject, T: np.ndarray, j0: int, standoff: float):
    """The checks of a pinch at hand pose ``T`` (:func:`evaluate_pose`) and its contacts on both sides of the hand:
    ``(contacts, touching, side, mid)`` (``side``: each contact's coordinate along the closing axis from the hand
    centre; ``mid``: the middle of the two sides' mean contacts, world), or None when a check fails or every contact
    is on one side."""
    found = _evaluate(cap, geo, T, j0, standoff)
    if found is None:
        return None
    contacts, touching = found
    side = (contacts - T[:3, 3]) @ T[:3, 1]
    if not (side.max() > 0 and side.min() < 0):
        return None
    mid = (contacts[side > 0].mean(0) + contacts[side < 0].mean(0)) / 2
    return contacts, touching, side, mid


def recheck_at(
    robot: Robot,
    grasp: SectionGrasp,
    transform_hand_to_world: np.ndarray,
    support_z: float,
    friction: float,
    min_lift_capacity: float | None,
    arm_slack_m: float | None = None,
    closure_required: bool = True,
    rise_slack_m: float | None = None,
) -> str | None:
    """The rule's checks of ``grasp``'s pre-shape at another hand pose (world, m; the object as the rule saw it, on
    a support at ``support_z``): the approach sweep and the closure (:func:`evaluate_pose`: every finger touches the
    object before the support, the sweep clear), contacts on both sides of the closing axis, where
    ``min_lift_capacity`` is given a lift capacity (:func:`lift_capacity` at ``friction``) above it, and where
    ``arm_slack_m`` is given a torque arm (the horizontal distance of the contacts' middle from the object's centre of
    mass, the rule's ``torque_arm``) at most that much (m) above the grasp's own. Where ``rise_slack_m`` is given, the
    hand's origin may be at most that much (m) above the grasp's own (``grasp.T``, world; any lower). With
    ``closure_required`` off, a pose where the closure finds no contacts on both sides passes (the other tests need
    contacts). Returns why the pose fails, or None where it passes. The hand is taken at the grasp's own pre-shape (the
    table row nearest its ``hand_values``), whatever the fingers of the moved configuration are."""
    cap = hand_table(robot, tripod=grasp.tripod)
    if cap is None:
        return "the grasp's hand table is missing"
    if rise_slack_m is not None:
        dz = float(transform_hand_to_world[2, 3] - grasp.T[2, 3])
        if dz > rise_slack_m:
            return f"the hand at the moved pose is {dz * 1000:.1f} mm above the rule's (slack {rise_slack_m} m)"
    j0 = int(np.argmin(np.linalg.norm(cap.values - grasp.hand_values, axis=1)))
    geo = grasp.excess_inputs[0]  # the rule's frame: support at z = 0
    T = np.array(transform_hand_to_world, dtype=np.float64, copy=True)
    T[2, 3] -= support_z
    found = _evaluate(cap, geo, T, j0, robot.metadata.pregrasp_standoff)
    if found is None:
        return "the rule's sweep or closure fails at the moved pose" if closure_required else None
    contacts, touching = found
    side = (contacts - T[:3, 3]) @ T[:3, 1]
    if not (side.max() > 0 and side.min() < 0):
        return "the rule's contacts at the moved pose are all on one side" if closure_required else None
    if arm_slack_m is not None:
        mid = contacts.mean(0) if grasp.tripod else (contacts[side > 0].mean(0) + contacts[side < 0].mean(0)) / 2
        arm = float(np.linalg.norm((mid - geo.com_world)[:2]))
        if arm > grasp.torque_arm + arm_slack_m:
            return f"the rule's torque arm at the moved pose grew by more than {arm_slack_m * 1000:.0f} mm"
    if min_lift_capacity is not None:
        normals = np.array([lift_normal(geo, h, f) for h, f in zip(contacts, touching, strict=True)])
        if lift_capacity(normals, friction) <= min_lift_capacity:
            return "the rule's contacts at the moved pose cannot lift the object"
    return None
