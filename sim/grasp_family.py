"""The grasp family of an executed grasp, by contact: how the closed hand holds the target.

The families are the calibration sampler's (:data:`sim.sampled_grasps.FAMILIES`): ``enclose``, ``rim_pinch``,
``side``, plus ``none`` where the closed hand holds nothing between its contacts. The harness classifies every trial
that closes the hand (:func:`executed_family`, recorded as ``TrialOutcome.grasp_family``) from ground truth
alone: the hand pose and the hand-object contacts at the end of closing and the target's surface at its pose
then. It reads no plan and no method, so every planning method is classified alike.

:func:`classify_grasp` (world frame, metres, degrees): with ``a`` the hand's approach axis (column 0 of
``transform_hand_to_world``), ``y`` its closing axis (column 1), ``l`` its lateral axis (column 2) and ``o`` its
origin (the hand centre, between the fingers),

1. ``none``: no hand-object contact, or no opposition along the closing axis: every contact on one side of the
   plane through ``o`` normal to ``y`` (a single finger resting on the object, nothing pressing against it);
2. ``side``: the approach is more than :data:`SIDE_TILT_DEG` (60) from straight down (world -z);
3. ``rim_pinch``, where the fingers pinch a thin part: the contacts' spread along ``y`` is at most
   :data:`RIM_MAX_WIDTH` (4 cm, the sampler's ``SamplingConfig.rim_max_width``) and either they hold part of
   the object's section, the spread less than :data:`PART_FRACTION` (half) of the object's extent along ``y`` (a
   lying plate's rim or a bowl's lip across its wall, a wire, a box edge), or the object is a thin wall taken at
   its top: it extends at least :data:`WALL_RATIO` (3) times the spread beyond the deepest contact along ``a``
   *and* at least that much along ``l`` (a plate standing in a rack pinched across its thickness at its top; a
   tall, narrow box held across its whole width from above is long along ``a`` only, and is enclosed);
4. ``enclose`` otherwise: the fingers close across the whole section, or squeeze a wide object from outside
   across a chord of it (three fingers on a bowl's rim, 8 cm apart along ``y`` on a 20 cm bowl), from within 60
   degrees of straight down.

Extents are the spans (max - min) of the target's surface samples (:func:`sim.sampled_grasps.surface_samples`,
:data:`SURFACE_STEP` apart) projected on the axis; the spread is the span of the contact points on ``y``.
"""

from __future__ import annotations

import numpy as np

from sim.sampled_grasps import FAMILIES, SamplingConfig, surface_samples

__all__ = [
    "GRASP_FAMILIES",
    "PART_FRACTION",
    "RIM_MAX_WIDTH",
    "SIDE_TILT_DEG",
    "SURFACE_STEP",
    "WALL_RATIO",
    "classify_grasp",
    "executed_family",
]

#: Every label :func:`classify_grasp` gives: the sampler's families and ``none`` (nothing held between contacts).
GRASP_FAMILIES = (*FAMILIES, "none")
SIDE_TILT_DEG = 60.0  # degrees: an approach farther than this from straight down is a side grasp
PART_FRACTION = 0.5  # contacts spread along the closing axis less than this share of the object's extent: a part
RIM_MAX_WIDTH = SamplingConfig.rim_max_width  # m: a rim pinch's contacts spread at most this along the closing axis
WALL_RATIO = 3.0  # a wall: the object extends this many spreads beyond the contacts along the approach and laterally
SURFACE_STEP = 0.005  # m between the target's surface samples (extents to within this)


def _span(points: np.ndarray, axis: np.ndarray) -> float:
    s = points @ axis
    return float(s.max() - s.min())


def classify_grasp(transform_hand_to_world, contact_points, object_points) -> str:
    """The grasp family (see the module docstring) of a closed hand at ``transform_hand_to_world`` (4x4, world)
    touching the target at ``contact_points`` ``(N, 3)`` (world, m; none at all: ``none``), the target's surface
    sampled at ``object_points`` ``(M, 3)`` (world, m, at its pose when the hand closed)."""
    C = np.asarray(contact_points, float).reshape(-1, 3)
    if len(C) == 0:
        return "none"
    T = np.asarray(transform_hand_to_world, float)
    a, y, lateral = T[:3, 0], T[:3, 1], T[:3, 2]
    side_of_centre = (C - T[:3, 3]) @ y
    if not (side_of_centre.min() < 0.0 < side_of_centre.max()):
        return "none"
    tilt = float(np.degrees(np.arccos(np.clip(-a[2] / np.linalg.norm(a), -1.0, 1.0))))
    if tilt > SIDE_TILT_DEG:
        return "side"
    P = np.asarray(object_points, float).reshape(-1, 3)
    spread = _span(C, y)
    if spread > RIM_MAX_WIDTH:
        return "enclose"
    if spread < PART_FRACTION * _span(P, y):
        return "rim_pinch"
    beyond = float((P @ a).max() - (C @ a).max())  # how far the object goes on past the deepest contact
    wall = beyond >= WALL_RATIO * spread and _span(P, lateral) >= WALL_RATIO * spread
    return "rim_pinch" if wall else "enclose"


def executed_family(run, contacts) -> str:
    """:func:`classify_grasp` of a trial's closed hand: ``run`` a :class:`sim.trial.TrialRun` at the end of
    closing, ``contacts`` its hand-object :class:`sim.trial.ContactRecord` list then."""
    if not contacts:
        return "none"
    obj = run.scene.objects[run.scene.target]
    points = surface_samples(obj.spec, run.object_pose(), SURFACE_STEP).points
    return classify_grasp(run.hand_pose(), [c.position for c in contacts], points)
