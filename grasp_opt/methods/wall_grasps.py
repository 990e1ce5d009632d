"""Pinches of a thin wall across its thickness (world frame, m, rad; the support plane horizontal at
``support_z``): a plate standing in a rack, a board on its edge, a dish on its side. The fingers close along the
wall's normal (perpendicular to its surface) and approach along the wall, onto its edge, towards its centre of
mass; the approach may be tilted anywhere from straight down to horizontal, so that an arm which cannot reach
over the top of a tall wall takes its edge from the side. It uses no class name.

1. **Wall.** The least-variance direction of the seen points (their principal axes) is the wall's normal ``n``;
   the points' spread along it (5-95% quantiles) is its thickness. A target thicker than
   :attr:`WallGraspConfig.max_thickness` is no wall and gets no grasp here.
2. **Approaches.** Directions ``d`` in the wall's plane every :attr:`WallGraspConfig.direction_step_deg`,
   those that do not rise (``d_z <= 0``: from above or level), each along lines parallel to it through the
   centre of mass and offset across it every :attr:`WallGraspConfig.offset_step` up to
   :attr:`WallGraspConfig.max_offset`. For an arm that does not orient its hand freely (a 5-dof arm, whose
   approach stays in the vertical plane through its base and the hand), ``d`` is projected onto that plane
   (through the base and the line's point level with the centre of mass). Along each line the wall's edge is
   where the points in the fingers' band (the hand's lateral extent about the line, and its opening across)
   end; the entry is the farthest of them from the line's point against ``d``.
3. **Hand poses.** Approach ``d``, closing axis ``n`` (made perpendicular to ``d``), the hand centred on the
   line (with :attr:`WallGraspConfig.centre_on_grip`, centred across the wall on the middle of the points within
   :attr:`WallGraspConfig.max_depth` of the entry instead: a dish's rim lies off the plane through its centre of
   mass, so a hand centred on that plane closes one finger on nothing), its fingertips ``depth`` behind the entry,
   ``depth`` from :attr:`WallGraspConfig.max_depth` to -1 cm in 1 cm steps (deepest first), with the pre-shape fitted
   (:func:`grasp_opt.methods.section_grasps` ``fitted_index``: the section's width plus 2 cm each side) or
   fully open. Each pose is checked as the top-down rule checks its own
   (:mod:`grasp_opt.methods.section_grasps` 3.: the sweep from the pre-grasp keeps 3 mm from the points and the
   support, each finger touches the object before its limit and before the support, contacts on both sides);
   the :attr:`WallGraspConfig.heights_kept` deepest valid poses per line and pre-shape are kept.
4. **Score** (lower is better): :attr:`WallGraspConfig.arm_weight` x the torque arm (horizontal distance from
   the contacts' middle to the centre of mass) plus a quarter of the gripped width plus half the distance of the
   grip's depth behind the entry from :attr:`WallGraspConfig.target_depth` plus
   :attr:`WallGraspConfig.slant_weight` x the slant (rad): the angle between the approach and the edge's inward
   normal, taken as the direction from the entry to the centre of mass in the wall's plane (an approach oblique
   to a rim meets it with one pad on its corner). Approaches slanted more than
   :attr:`WallGraspConfig.max_slant_deg` are left out.

The arm is not checked here: inverse kinematics, the arm's collisions and the path are the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.methods.section_grasps import (
    CLEARANCE,
    WIDTH_WEIGHT,
    PointObject,
    SectionGrasp,
    _hand_frame,
    fitted_index,
    pinch_contacts,
)
from kinematics import Robot, hand_table

__all__ = ["WallGraspConfig", "wall_normal", "wall_grasps"]


@dataclass(frozen=True)
class WallGraspConfig:
    max_thickness: float = 0.05  # [m] a target thicker than this along its least principal axis is no wall
    direction_step_deg: float = 15.0  # approaches in the wall's plane this far apart
    max_depth: float = 0.04  # [m] the deepest the fingertips go behind the wall's edge
    target_depth: float = 0.02  # [m] the preferred depth of the contacts behind the edge
    heights_kept: int = 2  # valid depths kept per approach line and pre-shape (the deepest)
    max_slant_deg: float = 180.0  # approaches further than this from the edge's inward normal are left out
    arm_weight: float = 1.0  # score per m of torque arm (as the top-down rule's)
    slant_weight: float = 0.2  # score per rad between the approach and the edge's inward normal
    max_offset: float = 0.12  # [m] approach lines up to this far from the centre of mass, across the approach
    offset_step: float = 0.02  # [m] between the approach lines
    centre_on_grip: bool = False  # the hand centred across the wall on the gripped part's middle, not on the line


def wall_normal(points: np.ndarray) -> tuple[np.ndarray, float]:
    """The least-variance direction of ``points`` ``(N, 3)`` (world; unit, sign arbitrary) and the points' spread
    along it (m, between the 5% and 95% quantiles)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    _, v = np.linalg.eigh(np.cov((p - p.mean(0)).T))
    n = v[:, 0]
    along = p @ n
    return n, float(np.quantile(along, 0.95) - np.quantile(along, 0.05))


def wall_grasps(
    robot: Robot,
    obj: PointObject,
    seen_world: np.ndarray,
    support_z: float = 0.0,
    config: WallGraspConfig | None = None,
    report: dict | None = None,
) -> list[SectionGrasp]:
    """Every wall pinch of ``obj`` (its points and centre of mass, world, the completed target) that passes the
    hand's checks, best first (module docstring). ``seen_world``: the target's seen points (world), whose principal
    axes give the wall. ``report``, when given, receives ``thickness_m`` and ``approaches`` (directions tried)."""
    cfg = config or WallGraspConfig()
    report = {} if report is None else report
    cap = hand_table(robot)
    seen = np.asarray(seen_world, dtype=np.float64).reshape(-1, 3)
    if len(seen) < 10 or len(obj.points_world) < 10:
        return []
    n, thickness = wall_normal(seen)
    report["thickness_m"] = thickness
    if thickness > cfg.max_thickness:
        report["approaches"] = 0
        return []
    shift = np.array([0.0, 0.0, support_z])
    geo = PointObject.from_points(obj.points_world - shift, obj.com_world - shift)  # the rule's frame: support z = 0
    P, com = geo.points_world, geo.com_world
    u1 = np.cross(n, [0.0, 0.0, 1.0])
    if np.linalg.norm(u1) < 1e-6:  # a horizontal wall: any horizontal direction lies in it
        u1 = np.array([1.0, 0.0, 0.0])
    u1 /= np.linalg.norm(u1)
    u2 = np.cross(n, u1)
    meta = robot.metadata
    band = max(abs(meta.enclosed_volume.lateral[0]), abs(meta.enclosed_volume.lateral[1]), cap.fingertip_radius + 0.005)
    planar = not meta.orients_freely  # the approach stays in the vertical plane through the base and the hand
    base_xy = robot.transform_base_to_world[:2, 3] - shift[:2]
    out: list[SectionGrasp] = []
    tried = 0
    for phi in np.radians(np.arange(0.0, 360.0, cfg.direction_step_deg)):
        d0 = np.cos(phi) * u1 + np.sin(phi) * u2
        if d0[2] > 1e-9:
            continue  # rising approaches (from below) are left out
        for offset in np.arange(-cfg.max_offset, cfg.max_offset + 1e-9, cfg.offset_step):
            w0 = np.cross(n, d0)
            line = com + offset * w0  # the approach line's point level with the centre of mass
            found = _line_grip(P, com, n, d0, line, planar, base_xy, band, cap.max_opening, cfg)
            if found is not None and cfg.centre_on_grip:  # the line moved across the wall onto the grip's middle
                found = _line_grip(
                    P, com, n, d0, line + found[-1] * found[1], planar, base_xy, band, cap.max_opening, cfg
                )
            if found is None:
                continue
            tried += 1
            d, c, line, entry, slant, width, middle = found
            if slant > np.radians(cfg.max_slant_deg) or width > cap.max_opening - 2 * CLEARANCE:
                continue
            middle = middle if cfg.centre_on_grip else 0.0
            fit = fitted_index(cap, width)
            for pre_name, j0 in (("fitted", fit), ("open", 0)) if fit > 0 else (("open", 0),):
                if cap.tip_gap[j0] < width + 2 * CLEARANCE:
                    continue
                reach = float(cap.tip_depth[j0:].max())
                valid = 0
                for depth in np.arange(cfg.max_depth, -0.01 - 1e-9, -0.01):
                    if valid >= cfg.heights_kept:
                        break
                    centre = line + middle * c + (entry - depth + reach) * (-d)
                    T = _hand_frame(d, c, centre)
                    found = pinch_contacts(cap, geo, T, j0, meta.pregrasp_standoff)
                    if found is None:
                        continue
                    contacts, touching, side, mid = found
                    arm = float(np.linalg.norm((mid - com)[:2]))
                    grip_depth = entry - float(-(mid - line) @ d)
                    score = cfg.arm_weight * arm + WIDTH_WEIGHT * width + 0.5 * abs(grip_depth - cfg.target_depth)
                    score += cfg.slant_weight * slant
                    Tw = T.copy()
                    Tw[:3, 3] += shift
                    out.append(
                        SectionGrasp(
                            score,
                            Tw,
                            cap.values[j0].copy(),
                            "wall",
                            width,
                            float(mid[2]),
                            arm,
                            pre_name,
                            (geo, contacts, touching, side, 0.0),
                        )
                    )
                    valid += 1
    report["approaches"] = tried
    out.sort(key=lambda g: g.score)
    return out


def _line_grip(P, com, n, d0, line, planar, base_xy, band, max_opening, cfg):
    """Along the approach line through ``line`` (world, m; the rule's frame), direction ``d0`` projected for a
    planar arm: ``(d, c, line, entry, slant, width, middle)`` (approach, closing axis, the line's point, the entry's
    distance against ``d``, the slant (rad), the gripped width and its middle across the wall from the line, m), or
    None where the line leaves the wall's plane or meets fewer than 3 points."""
    d = d0
    if planar:
        to = line[:2] - base_xy
        if np.linalg.norm(to) < 1e-6:
            return None
        m = np.array([-to[1], to[0], 0.0]) / np.linalg.norm(to)
        d = d0 - (d0 @ m) * m
        if np.linalg.norm(d) < 0.5:
            return None  # the approach leaves the wall's plane by more than 60 degrees
        d /= np.linalg.norm(d)
    c = n - (n @ d) * d
    c /= np.linalg.norm(c)
    lat = np.cross(d, c)
    r_line = P - line
    across = r_line @ c
    inband = (np.abs(r_line @ lat) <= band) & (np.abs(across) <= max_opening / 2)
    if inband.sum() < 3:
        return None
    outward = -(r_line[inband] @ d)  # distance from the line's point against the approach
    entry = float(outward.max())
    edge = P[inband][int(np.argmax(outward))] - com  # the edge's outward normal, in the wall's plane:
    edge -= (edge @ n) * n  # from the centre of mass to the entry
    if np.linalg.norm(edge) < 1e-6:
        return None
    slant = float(np.arccos(np.clip(-(edge @ d) / np.linalg.norm(edge), -1.0, 1.0)))
    span = across[inband][outward >= entry - cfg.max_depth]
    return d, c, line, entry, slant, float(np.ptp(span)), float(span.max() + span.min()) / 2
