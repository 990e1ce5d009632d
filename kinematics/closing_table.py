"""The hand's closing table: its collision geometry sampled into points (hand frame) for a grid of closing
values, from which come its largest opening and the fingertips' reach (hand frame: x approach, y closing,
z lateral; m, rad).

The closing dofs move together from their ``open`` to their ``closed`` values (``N_CLOSING`` rows); the
non-closing dofs (a spread) stay at ``open`` (the pinch table) or, for a hand with one spread dof and three
or more fingertips, at the value that spaces the open fingertips most evenly around the approach axis (the
tripod table; the BarrettHand: about pi/3, fingers 120 degrees apart). The **maximal opening** is the
largest clear gap between the fingertip pads of the +y and the -y finger groups with the tips at least
``TIP_AHEAD`` ahead of the palm face (for the tripod: twice the pads' least distance from the approach axis).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from kinematics.errors import RobotModelError
from kinematics.robot import Robot
from kinematics.surface_samples import geometry_surface_points

__all__ = ["HandTable", "hand_table", "tripod_spread"]

HAND_SPACING = 0.004  # m between finger surface samples
PALM_SPACING = 0.008  # m between palm surface samples (the palm only needs the approach's clearance)
N_CLOSING = 121  # closing values in the hand table, open -> closed
TIP_AHEAD = 0.02  # m the fingertips must be ahead of the palm face for the opening to count


@dataclass(frozen=True)
class HandTable:
    """The hand's geometry along its closing (hand frame, m). ``max_opening``: the largest clear gap
    between the two finger groups' pads (see the module docstring); ``fingertip_radius``: the median radius
    of the geometry nearest each fingertip."""

    robot: str
    max_opening: float
    fingertip_radius: float
    u: np.ndarray = field(repr=False)  # (K,) closing fraction 0 (open) .. 1 (closed)
    values: np.ndarray = field(repr=False)  # (K, n_hand) hand dof values of the table
    static_points: np.ndarray = field(repr=False)  # (M, 3) palm points, hand frame
    finger_points: dict = field(repr=False)  # finger (its first joint) -> (K, P, 3) its points, hand frame
    tip_gap: np.ndarray = field(repr=False)  # (K,) clear gap between the fingertip groups
    tip_depth: np.ndarray = field(repr=False)  # (K,) fingertips' least approach coordinate
    palm_face: float = 0.0  # approach coordinate of the palm's front face
    tripod: bool = False  # the table of the tripod pre-shape (spread that spaces the fingers evenly)


@lru_cache(maxsize=16)
def _hand_table_cached(folder: str, tripod: bool) -> HandTable | None:
    return _build_hand_table(Robot(folder), tripod=tripod)


def hand_table(robot: Robot, tripod: bool = False) -> HandTable | None:
    """The pinch table, or with ``tripod`` the tripod table (None for a hand without one), cached per robot
    folder (the base placement does not matter)."""
    return _hand_table_cached(str(robot.folder), bool(tripod))


def _finger_groups(robot: Robot, idx: list[int]) -> dict[int, int | None]:
    """Geometry index -> finger number (the first joint below the hand root that carries it), None for the palm."""
    model = robot.model
    root_joint = model.frames[robot.frame_id(robot.metadata.hand_root_body)].parentJoint
    out: dict[int, int | None] = {}
    for i in idx:
        j = robot.geom_model.geometryObjects[i].parentJoint
        if j == root_joint:
            out[i] = None
            continue
        while model.parents[j] != root_joint and j != 0:
            j = model.parents[j]
        out[i] = None if j == 0 else int(j)
    return out


def _radius(geometry) -> float:
    import coal

    if isinstance(geometry, coal.Capsule | coal.Cylinder | coal.Sphere):
        return float(geometry.radius)
    if isinstance(geometry, coal.Box):
        return float(np.min(geometry.halfSide))
    return 0.01


def tripod_spread(robot: Robot) -> float | None:
    """The value of the hand's one non-closing dof (the spread) that spaces the open fingertips most evenly
    around the approach axis (largest least angle between two of them), or None for a hand without one or
    with fewer than three fingertips."""
    meta = robot.metadata
    free = [k for k, d in enumerate(meta.hand_dofs) if not d.closing]
    if len(free) != 1 or len(meta.fingertip_frames) < 3:
        return None
    k = free[0]
    opens = np.array([d.open for d in meta.hand_dofs])
    best, best_sep = None, -1.0
    for v in np.linspace(meta.hand_dofs[k].lower, meta.hand_dofs[k].upper, 61):
        th = robot.theta_home.copy()
        vals = opens.copy()
        vals[k] = v
        th[robot.n_arm :] = vals
        T_inv = np.linalg.inv(robot.hand_pose(th))
        tips = robot.fingertip_positions(th) @ T_inv[:3, :3].T + T_inv[:3, 3]
        ang = np.sort(np.arctan2(tips[:, 2], tips[:, 1]))
        sep = float(np.diff(np.r_[ang, ang[0] + 2 * np.pi]).min())
        if sep > best_sep + 1e-9:
            best, best_sep = float(v), sep
    return best


def _build_hand_table(robot: Robot, tripod: bool = False) -> HandTable | None:
    meta = robot.metadata
    n_arm = robot.n_arm
    gobj = robot.geom_model.geometryObjects
    hand_bodies = set(meta.finger_bodies) | {meta.hand_root_body}
    idx = [i for i, b in enumerate(robot.geometry_bodies) if b in hand_bodies]
    local = {i: geometry_surface_points(gobj[i].geometry, HAND_SPACING) for i in idx}
    u = np.linspace(0.0, 1.0, N_CLOSING)
    opens = np.array([d.open for d in meta.hand_dofs])
    closed = np.array([d.closed if d.closing else d.open for d in meta.hand_dofs])
    if tripod:
        spread = tripod_spread(robot)
        if spread is None:
            return None
        for k, d in enumerate(meta.hand_dofs):
            if not d.closing:
                opens[k] = closed[k] = spread
    values = opens + u[:, None] * (closed - opens)
    theta0 = robot.theta_home.copy()

    def poses(hand_values):
        th = theta0.copy()
        th[n_arm:] = hand_values
        T_inv = np.linalg.inv(robot.hand_pose(th))
        G = {i: T_inv @ g for i, g in zip(idx, robot.geometry_poses(th)[idx], strict=True)}
        tips = robot.fingertip_positions(th) @ T_inv[:3, :3].T + T_inv[:3, 3]
        return G, tips

    group = _finger_groups(robot, idx)
    fingers = sorted({g for g in group.values() if g is not None})
    if not fingers:
        raise RobotModelError(
            f"{robot.name}: no finger geometry below the hand root {meta.hand_root_body!r} (check hand.json)"
        )
    G0, tips0 = poses(values[0])
    palm = {i: geometry_surface_points(gobj[i].geometry, PALM_SPACING) for i in idx if group[i] is None}
    static = np.vstack([palm[i] @ G0[i][:3, :3].T + G0[i][:3, 3] for i in palm])
    finger_points = {f: np.empty((len(u), sum(len(local[i]) for i in idx if group[i] == f), 3)) for f in fingers}
    tip_of = {}  # finger -> fingertip frame index (the nearest one at the open pose)
    for f in fingers:
        pts = np.vstack([local[i] @ G0[i][:3, :3].T + G0[i][:3, 3] for i in idx if group[i] == f])
        tip_of[f] = int(np.argmin([np.linalg.norm(pts - t, axis=1).min() for t in tips0]))
    side = {f: float(np.sign(tips0[tip_of[f], 1]) or 1.0) for f in fingers}
    radius = []
    for f in fingers:

        def dist_to_tip(i, f=f):
            return np.linalg.norm(local[i] @ G0[i][:3, :3].T + G0[i][:3, 3] - tips0[tip_of[f]], axis=1).min()

        near = min((i for i in idx if group[i] == f), key=dist_to_tip)
        radius.append(_radius(gobj[near].geometry))
    gap = np.empty(len(u))
    depth = np.empty(len(u))
    for j, vals in enumerate(values):
        G, tips = poses(vals)
        inner_plus, inner_minus = [], []
        for f in fingers:
            pts = np.vstack([local[i] @ G[i][:3, :3].T + G[i][:3, 3] for i in idx if group[i] == f])
            finger_points[f][j] = pts
            pad = pts[np.linalg.norm(pts - tips[tip_of[f]], axis=1) < 0.02]
            if side[f] > 0:
                inner_plus.append(pad[:, 1].min())
            else:
                inner_minus.append(pad[:, 1].max())
        depth[j] = min(tips[tip_of[f], 0] for f in fingers)
        if tripod:  # fingers around the axis: twice the pads' least distance from the approach axis
            gap[j] = 2 * min(
                float(np.hypot(p[:, 1], p[:, 2]).min())
                for p in (
                    fp[np.linalg.norm(fp - tips[tip_of[f]], axis=1) < 0.02]
                    for f, fp in ((f, finger_points[f][j]) for f in fingers)
                )
            )
        elif inner_plus and inner_minus:
            gap[j] = min(inner_plus) - max(inner_minus)
        else:  # all fingers on one side: against the hand's axis
            gap[j] = 2 * (min(inner_plus) if inner_plus else -max(inner_minus))
    palm_face = float(static[:, 0].max())
    ok = depth >= palm_face + TIP_AHEAD
    max_opening = float(gap[ok].max()) if ok.any() else 0.0
    return HandTable(
        robot.name,
        max_opening,
        float(np.median(radius)),
        u,
        values,
        static,
        finger_points,
        gap,
        depth,
        palm_face,
        tripod,
    )
