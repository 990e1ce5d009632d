"""Side grasps of an object given as surface points: the hand approaches level, the closing axis level across
the object, the fingers in a horizontal band around a contact height (world frame, m, rad; the support plane
horizontal at ``support_z``).

The family the top-down sections (:mod:`grasp_opt.methods.section_grasps`) cannot make: a tall object taken
round its middle rather than at its top, an object whose top is out of reach from above. Same hand checks and
the same kind of score as the top-down rule, so the two families rank together.

1. **Approaches.** Level directions: for an arm that orients its hand freely (``arm_orientation`` "any"),
   ``SIDE_AZIMUTHS`` directions evenly round the object, starting from the one pointing away from the robot's
   base; for an arm whose approach stays in the vertical plane through its base ("vertical_plane", a 5-dof
   arm), the one direction from the base towards the object's centre of mass. The closing axis is the level
   direction across the approach; the hand's lateral axis is then vertical.
2. **Sections.** Per contact height (the centre of mass's height and the height halfway between it and the
   lowest the hand's lateral band clears the support by ``SUPPORT_CLEARANCE``), the object's points within the
   band (the hand's lateral half-extent) give the section across the closing axis; the whole of it is
   enclosed (its middle is the hand's closing centre). Sections wider than the hand opens are skipped.
3. **Depths.** The hand centre slides along the approach: from where the palm's front face is
   ``PALM_GAP`` before the section's nearest point, back in ``DEPTH_STEP`` steps; a depth where the
   fingertips do not pass the centre of mass is not tried. Each pose, with the pre-shape fitted (the most
   closed whose fingertip gap is the section width plus ``FIT_MARGIN`` a side) or fully open, passes the
   top-down rule's checks (:func:`grasp_opt.methods.section_grasps.pinch_contacts`: the approach sweep keeps
   3 mm from the points and the support, each finger closes onto the object before its limit and before the
   support, contacts on both sides). The first ``DEPTHS_KEPT`` valid depths per section and pre-shape are kept.
4. **Score** (lower is better; the top-down rule's terms): the torque arm (horizontal distance from the
   centre of mass to the middle of the two sides' contacts), plus half the distance of the contact height
   from the centre of mass's, a quarter of the gripped width, 0.3 x the gap between the palm face and the
   object, 0.01 for a fully open pre-shape where a fitted one exists, and ``side_weight`` (the caller's: how
   much a level approach is disfavoured against one from above).
"""

from __future__ import annotations

import numpy as np

from grasp_opt.methods.section_grasps import CLEARANCE as SWEEP_CLEARANCE
from grasp_opt.methods.section_grasps import (
    CONE_SLACK_DEG,
    OPEN_WEIGHT,
    PALM_WEIGHT,
    WIDTH_WEIGHT,
    PointObject,
    SectionGrasp,
    fitted_index,
    pinch_contacts,
)
from kinematics import Robot, hand_table

__all__ = ["side_grasps"]

SIDE_AZIMUTHS = 8  # level approaches round the object for an arm that orients its hand freely
SUPPORT_CLEARANCE = 0.01  # m between the support and the lowest the hand's lateral band may go
PALM_GAP = 0.005  # m: the deepest hand's palm face this far before the section's nearest point
DEPTH_STEP = 0.01  # m between the hand depths searched
DEPTH_STEPS = 8  # at most this many depths per section and pre-shape
DEPTHS_KEPT = 2  # valid depths kept per section and pre-shape (the deepest ones)
TILTS_DEG = (45.0, 67.5, 90.0)  # approach tilts from straight down for an arm whose approach stays in a vertical plane


def _approaches(robot: Robot, com_world: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """(approach, closing axis) pairs (world, unit) for ``robot`` at an object whose centre of mass is
    ``com_world``: level approaches (and, for an arm whose approach stays in the vertical plane through its base,
    the tilted ones of ``TILTS_DEG``), each with the level closing axis across it."""
    base = robot.transform_base_to_world[:3, 3]
    radial = np.array([com_world[0] - base[0], com_world[1] - base[1], 0.0])
    norm = float(np.linalg.norm(radial))
    radial = radial / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])
    if robot.metadata.orients_freely:
        psi0 = float(np.arctan2(radial[1], radial[0]))
        psis = [psi0 + k * 2 * np.pi / SIDE_AZIMUTHS for k in range(SIDE_AZIMUTHS)]
        levels = [np.array([np.cos(p), np.sin(p), 0.0]) for p in psis]
        return [(a, np.array([-a[1], a[0], 0.0])) for a in levels]
    c = np.array([-radial[1], radial[0], 0.0])
    down = np.array([0.0, 0.0, -1.0])
    tilts = np.radians(TILTS_DEG)
    return [(np.sin(t) * radial + np.cos(t) * down, c) for t in tilts]


def side_grasps(
    robot: Robot, obj: PointObject, support_z: float = 0.0, side_weight: float = 0.0, report: dict | None = None
) -> list[SectionGrasp]:
    """Every side grasp of ``obj`` that passes the hand's checks (module docstring), best first; ``kind`` is
    ``"side"``. ``support_z``: the support plane's height (world, m). ``report``, when given, receives
    ``side_sections`` (sections that fit the hand)."""
    cap = hand_table(robot)
    shift = np.array([0.0, 0.0, support_z])
    P = obj.points_world - shift  # the checks' support is z = 0
    com = obj.com_world - shift
    geo = PointObject.from_points(P, com)
    meta = robot.metadata
    band = float(max(abs(meta.enclosed_volume.lateral[0]), abs(meta.enclosed_volume.lateral[1])))
    band = max(band, cap.fingertip_radius + 0.005)
    z_top = float(P[:, 2].max())
    z_low = band + SUPPORT_CLEARANCE  # the lowest level hand centre: its band clear of the support
    cone = float(np.arctan(0.5) + np.radians(CONE_SLACK_DEG))
    sections = 0
    out: list[SectionGrasp] = []
    rel_all = P - com
    for a, c in _approaches(robot, com):
        lat = np.cross(a, c)
        if abs(lat[2]) > 0.99:  # level: the band's heights, the centre of mass's and halfway below it
            z_com = float(min(max(com[2], z_low), z_top - band))
            if z_com < z_low:
                continue  # too low for a level hand
            offsets = sorted({round(z_com - com[2], 4), round(0.5 * (z_low + z_com) - com[2], 4)}, reverse=True)
            offsets = [o * float(np.sign(lat[2])) for o in offsets]
        else:
            offsets = [0.0]
        for off in offsets:
            in_band = np.abs(rel_all @ lat - off) <= band
            if not in_band.any():
                continue
            rel = rel_all[in_band]
            u, x = rel @ c, rel @ a
            lo, hi = float(u.min()), float(u.max())
            width = hi - lo
            if width + 2 * SWEEP_CLEARANCE > cap.max_opening:
                continue
            sections += 1
            centre = com + c * (lo + hi) / 2 + lat * off
            x_near = float(x.min())  # the section's nearest point along the approach, from the centre of mass
            fit = fitted_index(cap, width)
            for pre_name, j0 in (("fitted", fit), ("open", 0)) if fit > 0 else (("open", 0),):
                if cap.tip_gap[j0] < width + 2 * SWEEP_CLEARANCE:
                    continue
                reach = float(cap.tip_depth[j0:].max())
                s0 = cap.palm_face + PALM_GAP - x_near  # the hand centre this far back from the centre of mass
                kept = 0
                for k in range(DEPTH_STEPS):
                    if kept >= DEPTHS_KEPT:
                        break
                    s = s0 + k * DEPTH_STEP
                    if s > reach - cap.fingertip_radius:
                        break  # the fingertips no longer pass the centre of mass
                    T = np.eye(4)
                    T[:3, 0], T[:3, 1], T[:3, 2] = a, c, lat
                    T[:3, 3] = centre - s * a
                    found = pinch_contacts(cap, geo, T, j0, meta.pregrasp_standoff)
                    if found is None:
                        continue
                    contacts, touching, side, mid = found
                    arm = float(np.linalg.norm((mid - com)[:2]))
                    palm_gap = max(0.0, float(x_near + s - cap.palm_face))
                    score = (
                        arm
                        + 0.5 * abs(float(mid[2]) - float(com[2]))
                        + WIDTH_WEIGHT * width
                        + PALM_WEIGHT * palm_gap
                        + side_weight
                    )
                    if pre_name == "open" and fit > 0:
                        score += OPEN_WEIGHT
                    T[2, 3] += support_z
                    out.append(
                        SectionGrasp(
                            score,
                            T,
                            cap.values[j0].copy(),
                            "side",
                            float(width),
                            float(mid[2]),
                            arm,
                            pre_name,
                            (geo, contacts, touching, side, cone),
                        )
                    )
                    kept += 1
    if report is not None:
        report["side_sections"] = sections
    out.sort(key=lambda g: g.score)
    return out
