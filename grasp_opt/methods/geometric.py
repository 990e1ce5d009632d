"""``geometric``: top-down pinch and tripod grasps of the observed target (:mod:`grasp_opt.methods.section_grasps`, the
rule the harness's best-case grasps use on the true surface), ranked by the rule's own score.

From the observation only: the target mask's points above the support (all points above it without a mask), as
the sensor gave them (``raw_points``; the 5x5 median filter lowers the visible top, and the grasps with it), the
largest connected cluster of them (points within ``cluster_radius`` of each other: stray and mixed pixels at
silhouettes are left out) with every other cluster at least ``cluster_keep_fraction`` of its size (a plate seen
edge-on in a dish rack breaks into two halves of 90-150 points), completed down to the support plane (each observed
point extruded straight down in ``extrude_step`` steps: the object is taken to fill the space below what the sensor
sees of it, the usual assumption for objects standing on a table), and sampled on a ``voxel`` grid. The centre of
mass is the centroid of the completed points. The rule's grasps are placed by inverse kinematics in the rule's order
(with ``half_turn_twins``, a grasp of a ``half_turn_symmetric`` hand that IK does not reach is tried turned half a
turn about its approach axis: :func:`kinematics.solve_grasp_ik`); a configuration is proposed where IK lands the hand
within ``position_tolerance`` of the rule's hand pose and ``rotation_tolerance_deg`` of its rotation, and the
non-finger links are clear of the rest of the cloud. The hand's clearance from the target itself is the rule's sweep
and closure test on the completed points (3 mm), so the method's grasp checker (the plan context's, which the
planner's straight approach uses too) holds the cloud without the target's own points (:func:`near_target`: with
``target_gap_shape`` "surface", the points within ``target_gap`` of a completed target point in 3-D, the range noise
about its surface; with "column", those within ``target_gap`` of its footprint at any height, which also hides a
neighbour beside it or anything above it); the path from the robot's start to the pre-grasp is checked against the
whole cloud, every link. The learned score of each configuration's features is reported beside it
(``log_p_cloud``) but does not order them: ``priority`` is the negated rule score. The planner then takes the first
with a plan.

The unseen back half is completed by symmetry (``visibility_mirror``, on by default): the seen points and their
mirror image about the vertical plane facing the camera that the sensor's free space contradicts least
(:func:`visibility_mirror`; planes probed with the denoised points, the raw ones mirrored), before the completion
to the support. A sensor sees the near side of an object, so the seen points' centroid lies towards the camera (2 cm
on a ball or an apple, 5 cm on a helmet). The far end of the least violated run of planes is taken
(``mirror_plane`` "far"; its mean lies towards the camera, see :func:`visibility_mirror`). Where no plane is
consistent (every one has more than ``mirror_max_violation`` of its mirrored points where the sensor saw through),
the points stay as seen. The older ``mirror`` (about the vertical plane through the target's top,
:func:`mirror_about_top`) is off by default: the top of a lying plate or a block is not over its middle. What was
measured for these choices, and for the variants left out, is in docs/decisions.md ("Earlier choices of
``geometric``'s completion").

The tripod's poses (the rule's wide enclosures from above) are checked on the completion of the seen points with
their heights capped at a local quantile (``top_cap_quantile``, ``top_cap_scope`` "tripod"; :func:`capped_heights`):
the range noise lifts a target's highest points 3-4 cm above its top, and the palm must otherwise clear them. The
pinches keep the seen heights, which hold a rim or an edge the cap would flatten.

A refinement that ends this method (``geometric_refined``) may back a tripod row's hand off along its approach by at
most ``tripod_backoff`` (``ScoredGrasps.max_backoff_m``; the other rows are free, unless ``backoff_scope`` is
"cradle": then also every section grasp whose contacts do not cradle the body from below, or "all": every row): the
tripod closes round a wide body low under its capped top, and a hand backed off closes its fingers higher up the
body's shoulder, where a dome's surface faces up more steeply than the friction holds. With ``refine_tripod`` off
(``ScoredGrasps.refinable``) the tripod's rows are kept as the rule placed them, not refined at all.

For a hand without a tripod table (a parallel jaw; ``masked_median_scope`` "pinch"), each raw target point is first
moved along its own pixel's ray to the median depth of the target mask's own pixels in a ``masked_median_px`` x
``masked_median_px`` window (9; :func:`grasp_opt.perception.cloud.masked_median_points`): a window at the silhouette
reads none of the background, so the target keeps its top and sides while the range noise, which lifts a seen top
2 cm and widens a seen section 1-2 cm, falls to a few millimetres. The raw points are kept where they are open at the
top (:func:`open_top`: a bowl, a cup, whose thin wall a window wider than it would erase) or a standing wall the wall
pinches take (a plate in a rack, whose rim the silhouette's one-sided windows would move);
``diagnostics["sections"]["masked_median"]`` says which. The raw range noise alone can make a low closed target look
open (its seen top spreads over 1-2 cm); with ``open_top_filtered`` (off by default) the raw points are kept only
where the filtered points are open at the top as well (:func:`open_top` of them, at any height). A hand with a tripod
keeps its raw points: its wide enclosures already read capped heights (above).

Where the raw points admit no section grasp, the denoised ones (completed the same way) are tried before the
fallback (``denoised_retry``, ``diagnostics["denoised_retry"]``): the range noise spreads a target along the view,
and a 5 cm box seen end-on can look wider than a parallel jaw opens. The retry is a second section search with the
same budget (``max_sections``), so such a plan can take up to twice as long. The budget is a count, so the same
observation gives the same grasp under any load; ``diagnostics["sections"]`` says how many sections fit the hand and
how many were searched.

A thin target (its seen points within 5 cm along their thinnest direction: a plate standing in a rack) also gets
the wall pinches of :mod:`grasp_opt.methods.wall_grasps` (closing along the wall's normal onto its edge); with
``wall_order`` "after" (the default) their rows come after every section grasp's, so they are tried where no section
grasp has a path; "first" puts them before.

The lift test (``lift_test``, on) drops the section grasps whose contacts cannot carry the object up: their lift
capacity (:func:`grasp_opt.methods.section_grasps.lift_capacity`, the upward force per unit of squeeze that the
contacts' friction, at ``friction``, leaves once the squeeze's own downward push on surfaces facing up is taken off;
normals from :func:`~grasp_opt.methods.section_grasps.lift_normal`) must exceed ``min_lift_capacity``.
``diagnostics["sections"]["lift_rejected"]`` counts the grasps it dropped.

The side family (:mod:`grasp_opt.methods.side_grasps`: level approaches, and tilted ones for an arm whose approach
stays in a vertical plane) is by default the fallback where no top-down grasp is left after the lift test (``side``
``"fallback"``; its grasps take the lift test too, ``side_lift_rejected``); ``"off"`` leaves it out, ``"merge"``
ranks its grasps with the top-down ones (``side_weight`` added to their score); the method ``geometric_side`` is
``geometric`` with ``"merge"``.

Where the target has no 3-D points (a dark surface returns no depth), the rule runs on the prism of its
silhouette (:func:`silhouette_prism`: the mask's rays meeting the support plane give the foot and width, the
depth is taken equal to the width, the height read where the silhouette crosses the plane
``dark_plane_fraction`` of that depth beyond the foot); ``diagnostics["dark_target"]`` gives the assumed depth.
Where even that gives nothing or no section grasp is reachable, the method falls back to the paper's sampler
(``paper``) on the same plan context, and says so: ``fallback`` is ``"paper"`` (the result's
:meth:`~grasp_opt.GraspResult.summary` shows ``geometric -> paper`` and why), ``diagnostics["fallback"]`` holds the
rule's rejections.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from grasp_opt.errors import PlannerInputError
from grasp_opt.jit import compiled
from grasp_opt.methods.candidates import Candidates, mask_proposals
from grasp_opt.methods.clearance import clearance_checker
from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from grasp_opt.methods.paper_sampling import PaperSampling
from grasp_opt.methods.section_grasps import PointObject, footprint_rectangle_axes, recheck_at, section_grasps
from grasp_opt.methods.side_grasps import side_grasps
from grasp_opt.methods.wall_grasps import WallGraspConfig, wall_grasps, wall_normal
from grasp_opt.perception.cloud import (
    SUPPORT_BAND_M,
    CloudIndex,
    PreparedCloud,
    masked_median_points,
    median_depth,
    voxel_downsample,
)
from grasp_opt.perception.grid import Grid
from grasp_opt.perception.observation import project
from grasp_opt.score.features import compute_features
from kinematics import CollisionChecker, Robot, hand_table, solve_grasp_ik

__all__ = [
    "GeometricConfig",
    "TargetCompletion",
    "complete_target",
    "standing_wall",
    "GeometricGrasps",
    "GeometricSide",
    "complete_to_support",
    "largest_cluster",
    "near_target",
    "open_top",
    "least_violated_run",
    "by_direction",
    "mirror_about_top",
    "silhouette_prism",
    "filtered_twins_near",
    "visibility_mirror",
    "MirrorChoice",
]

#: ``GeometricConfig.side``: no side grasps, side grasps only where no top-down grasp passes, or both ranked together.
SIDE_MODES = ("off", "fallback", "merge")
#: ``GeometricConfig.wall_order``: where a thin target's wall pinches rank against its section grasps.
WALL_ORDERS = ("after", "first")
#: ``GeometricConfig.pinch_face_axes``: the axes the pinches turn to (the completion's or the seen rectangle's).
FACE_AXES_SOURCES = ("completed", "seen_rectangle")
#: What :func:`near_target` measures the gap to: the target's footprint (any height) or its completed points.
TARGET_GAP_SHAPES = ("column", "surface")
#: Where :attr:`GeometricConfig.top_cap_quantile` applies: every grasp of the rule, or only the tripod's (the wide
#: enclosures from above; the pinches of rims, edges and narrow sections keep the seen heights).
TOP_CAP_SCOPES = ("all", "tripod")
#: Which hands :attr:`GeometricConfig.masked_median_px` applies to: "all", or only a "pinch" hand (one without a
#: tripod table, every grasp of its rule a pinch: a parallel jaw; a tripod hand's wide enclosures read capped heights).
MASKED_MEDIAN_SCOPES = ("all", "pinch")
#: Which hands the rule's re-check of a refined row applies to (:attr:`GeometricConfig.rule_recheck_scope`): "all", or
#: only a "pinch" hand (one without a tripod table: a parallel jaw).
RULE_RECHECK_SCOPES = ("all", "pinch")
#: A wall whose normal lies within this of level stands (a plate in a rack): its raw points are kept (``_wall``).
STANDING_WALL_DEG = 30.0
#: The rows whose back-off ``GeometricConfig.tripod_backoff`` bounds (``GeometricConfig.backoff_scope``).
BACKOFF_SCOPES = ("all", "cradle", "tripod")


@dataclass(frozen=True)
class GeometricConfig:
    raw_points: bool = True  # the sensor's points of the target, not the denoised ones (see the docstring)
    # with ``raw_points``, each target point at the median depth of the mask's own pixels in a window of this many
    # pixels a side (``masked_median_points``; odd, >= 3; None: the raw depths), but where the raw points are open at
    # the top (``open_top``) or a standing wall the wall pinches take (a plate in a rack); see the docstring
    masked_median_px: int | None = 9
    masked_median_scope: str = "pinch"  # the hands it applies to (``MASKED_MEDIAN_SCOPES``)
    open_top_filtered: bool = False  # the raw points kept only where the filtered ones are open at the top too
    above_support: float = 0.004  # [m] target points at least this far above the support plane
    cluster_radius: float = 0.015  # [m] points this close are one cluster
    cluster_keep_fraction: float = 0.2  # clusters at least this fraction of the largest's size are kept with it
    extrude_step: float = 0.004  # [m] steps of the completion down to the support
    voxel: float = 0.003  # [m] grid of the completed points
    max_ik: int = 12  # the rule's best grasps tried with IK
    position_tolerance: float = 0.005  # [m]
    rotation_tolerance_deg: float = 10.0
    # for a ``half_turn_symmetric`` hand (``hand.json``), where IK does not reach a grasp, the same grasp turned half a
    # turn about its approach axis is tried too (a wrist roll's joint limits may leave one of the two out of reach)
    half_turn_twins: bool = True
    friction: float = 0.5  # assumed friction coefficient (only reported: the antipodal excess)
    target_gap: float = 0.03  # [m] cloud points this close to the target leave the grasp checker (``near_target``)
    target_gap_shape: str = "surface"  # "column": close to its footprint, at any height; "surface": to its points
    # where the completion was made of masked-median points, a mask pixel whose filtered point lies within
    # ``target_gap`` of it is the target's own too, wherever its denoised point lies (``filtered_twins_near``)
    own_pixels_by_twin: bool = False
    fallback: bool = True  # the paper's sampler where the rule proposes nothing
    mirror: bool = False  # complete the unseen back half by its mirror about the top (off: see the docstring)
    top_quantile: float = 0.9  # the target's top: its points above this height quantile
    dark_targets: bool = True  # a target without depth: the prism of its silhouette (``silhouette_prism``)
    # where the prism's height is read: the silhouette carried onto the vertical plane this fraction of the assumed
    # depth beyond the target's foot (``silhouette_prism``'s ``plane_fraction``; 0.5 its centre, 1 its far side)
    dark_plane_fraction: float = 0.5
    max_sections: int = 12  # sections searched per completion, level by level over the closing axes (decisions.md)
    visibility_mirror: bool = True  # complete the unseen back by ``visibility_mirror`` (see the docstring)
    mirror_tolerance: float = 0.02  # [m] a mirrored point this far in front of the seen depth is a violation
    mirror_max_violation: float = 0.15  # no mirror where every plane's violated fraction exceeds this
    mirror_plane: str = "far"  # which plane of the least violated run: its "far" end or its "mean" (docstring)
    # the mirror plane held so that the completion is no deeper along the view than the larger of the seen depth and
    # the seen width across the view (``visibility_mirror``'s ``depth_cap``)
    mirror_depth_cap: bool = False
    denoised_retry: bool = True  # where the raw points admit no section grasp, the denoised ones are tried
    side: str = "fallback"  # level approaches (``side_grasps``): "off", "fallback" (where no top-down grasp), "merge"
    side_weight: float = 0.0  # score added to a side grasp when ranked with the top-down ones
    wall_grasps: bool = True  # a thin target: pinches across its wall (``wall_grasps``) beside the section grasps
    wall_order: str = "after"  # wall rows "after" the section grasps' (tried where none has a path), or "first"
    wall: WallGraspConfig = WallGraspConfig()  # the wall pinches' settings
    wall_max_ik: int = 40  # the wall pinches tried with IK (each approach line's best first: ``by_direction``)
    lift_test: bool = True  # drop section grasps whose contacts cannot carry the object up (``lift_capacity``)
    min_lift_capacity: float = 0.0  # [N per N of squeeze] the least lift capacity a section grasp keeps
    top_cap_quantile: float | None = 0.75  # the rule's seen heights capped at this local quantile (``capped_heights``)
    top_cap_radius: float = 0.015  # [m] the horizontal neighbourhood of that quantile
    top_cap_scope: str = "tripod"  # where the capped top counts: "all" the rule's grasps, or only its "tripod" ones
    tripod_backoff: float | None = 0.005  # [m] how far refinement may back a tripod row's hand off (None: free)
    # the rows that bound holds: the "tripod" ones; those and every section grasp whose contacts do not cradle the
    # body from below ("cradle": no lift capacity without friction, ``lift_capacity(0)`` <= 0); or "all" the rows
    backoff_scope: str = "tripod"
    # where the seen target is open at the top (``open_top``: a bowl, a cup), the rule's contacts this far under
    # its top (m; None: the rule's target height, just under the widest completed section, for every target)
    rim_contact_depth: float | None = None
    # kept free each side of a pinched section beyond the approach clearance (m; ``section_grasps`` ``width_slack``):
    # a pinch whose open fingertips clear the seen section by less does not take it (the tripod's are not affected)
    pinch_width_slack: float = 0.0045
    # score per rad by which a pinch's closing axis turns from the nearer horizontal principal axis of the completed
    # target (``section_grasps`` ``face_weight``: a parallel jaw's pads on a box's faces), for a hand without a
    # tripod table only (a parallel jaw); 0: off
    pinch_face_weight: float = 0.05
    # the box faces the pinches turn to: "completed", the horizontal principal axes of the completed target;
    # "seen_rectangle", the sides of the least-area rectangle round the seen points' footprint
    # (``footprint_rectangle_axes``)
    pinch_face_axes: str = "completed"
    refine_tripod: bool = True  # whether a refinement may move the tripod's rows at all (off: kept as placed)
    fingers_clear_on_approach: bool = True  # the open fingers kept out of the neighbours on the straight approach
    score_without_neighbours: bool = False  # a refinement's score reads the cloud less the neighbours (score_index)
    # a refinement's step re-checked by the rule at the moved pose (``recheck_at``; off by default):
    rule_arm_slack: float | None = None  # [m] the rule's torque arm may grow by at most this (None: not checked)
    rule_rise_slack: float | None = None  # [m] the hand may rise by at most this (None: not checked)
    rule_closure_required: bool = True  # the rule's sweep and closure must find contacts on both sides
    rule_lift_recheck: bool = False  # and those contacts must pass the lift test (``lift_test``'s capacity)
    rule_recheck_scope: str = "pinch"  # the hands those re-checks apply to (``RULE_RECHECK_SCOPES``)

    def __post_init__(self) -> None:
        for name in ("position_tolerance", "rotation_tolerance_deg"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v) or v <= 0:
                raise PlannerInputError(f"GeometricConfig.{name} must be a positive number; got {v!r}")
        if self.wall_order not in WALL_ORDERS:
            raise PlannerInputError(
                f"GeometricConfig.wall_order is {self.wall_order!r}; use one of {', '.join(WALL_ORDERS)}"
            )
        if self.target_gap_shape not in TARGET_GAP_SHAPES:
            raise PlannerInputError(
                f"GeometricConfig.target_gap_shape is {self.target_gap_shape!r}; use one of "
                f"{', '.join(TARGET_GAP_SHAPES)}"
            )
        if self.side not in SIDE_MODES:
            raise PlannerInputError(f"GeometricConfig.side is {self.side!r}; use one of {', '.join(SIDE_MODES)}")
        f = self.dark_plane_fraction
        if isinstance(f, bool) or not isinstance(f, int | float) or not 0.0 <= f <= 1.0:
            raise PlannerInputError(f"GeometricConfig.dark_plane_fraction must be a fraction in [0, 1]; got {f!r}")
        if not np.isfinite(self.side_weight):
            raise PlannerInputError(f"GeometricConfig.side_weight must be a finite score; got {self.side_weight!r}")
        q = self.top_cap_quantile
        if q is not None and not (isinstance(q, (int, float)) and 0.0 < q <= 1.0):
            raise PlannerInputError(f"GeometricConfig.top_cap_quantile must be a quantile in (0, 1] or None; got {q!r}")
        if self.top_cap_scope not in TOP_CAP_SCOPES:
            raise PlannerInputError(
                f"GeometricConfig.top_cap_scope is {self.top_cap_scope!r}; use one of {', '.join(TOP_CAP_SCOPES)}"
            )
        if not (np.isfinite(self.top_cap_radius) and self.top_cap_radius > 0):
            raise PlannerInputError(
                f"GeometricConfig.top_cap_radius must be a positive distance in metres; got {self.top_cap_radius!r}"
            )
        if self.backoff_scope not in BACKOFF_SCOPES:
            raise PlannerInputError(
                f"GeometricConfig.backoff_scope is {self.backoff_scope!r}; use one of {', '.join(BACKOFF_SCOPES)}"
            )
        b = self.tripod_backoff
        if b is not None and not (isinstance(b, (int, float)) and np.isfinite(b) and b >= 0):
            raise PlannerInputError(
                f"GeometricConfig.tripod_backoff must be a distance >= 0 in metres or None; got {b!r}"
            )
        px = self.masked_median_px
        if px is not None and not (isinstance(px, int) and not isinstance(px, bool) and px >= 3 and px % 2 == 1):
            raise PlannerInputError(
                f"GeometricConfig.masked_median_px must be an odd window side in pixels, at least 3, or None; "
                f"got {px!r}"
            )
        if self.rule_recheck_scope not in RULE_RECHECK_SCOPES:
            raise PlannerInputError(
                f"GeometricConfig.rule_recheck_scope is {self.rule_recheck_scope!r}; use one of "
                f"{', '.join(RULE_RECHECK_SCOPES)}"
            )
        if self.masked_median_scope not in MASKED_MEDIAN_SCOPES:
            raise PlannerInputError(
                f"GeometricConfig.masked_median_scope is {self.masked_median_scope!r}; use one of "
                f"{', '.join(MASKED_MEDIAN_SCOPES)}"
            )
        h = self.rule_rise_slack
        if h is not None and (isinstance(h, bool) or not isinstance(h, int | float) or not 0.0 <= h <= 0.05):
            raise PlannerInputError(
                f"GeometricConfig.rule_rise_slack must be None or a distance in metres, 0 to 0.05; got {h!r}"
            )
        w = self.pinch_width_slack
        if not (isinstance(w, (int, float)) and not isinstance(w, bool) and np.isfinite(w) and 0.0 <= w < 0.05):
            raise PlannerInputError(
                f"GeometricConfig.pinch_width_slack must be a distance in metres, 0 to 0.05; got {w!r}"
            )
        if self.pinch_face_axes not in FACE_AXES_SOURCES:
            raise PlannerInputError(
                f"GeometricConfig.pinch_face_axes is {self.pinch_face_axes!r}; use one of "
                f"{', '.join(FACE_AXES_SOURCES)}"
            )
        f = self.pinch_face_weight
        if not (isinstance(f, (int, float)) and not isinstance(f, bool) and np.isfinite(f) and 0.0 <= f <= 1.0):
            raise PlannerInputError(f"GeometricConfig.pinch_face_weight must be a score per radian, 0 to 1; got {f!r}")
        d = self.rim_contact_depth
        if d is not None and not (isinstance(d, (int, float)) and np.isfinite(d) and d > 0):
            raise PlannerInputError(
                f"GeometricConfig.rim_contact_depth must be a positive distance in metres or None; got {d!r}"
            )
        if not np.isfinite(self.min_lift_capacity):
            raise PlannerInputError(
                f"GeometricConfig.min_lift_capacity must be a finite force per unit of squeeze (N per N, 0 by "
                f"default); got {self.min_lift_capacity!r}"
            )


def _no_cradle(g) -> bool:
    """Whether section grasp ``g``'s contacts carry nothing up without friction (their outward normals, summed, do
    not face down: a wall, a shoulder above the widest section; ``lift_capacity`` at friction 0). A hand
    backed off from such contacts closes higher up a body that narrows or ends there; from contacts that cradle the
    body from below, it closes nearer the widest section. The wall pinches are not lift-tested: never bounded here."""
    return g.kind != "wall" and not g.lift_capacity(0.0) > 0.0


#: :func:`open_top`: the middle of the footprint is this fraction of its half extent around its centre; the middle lies
#: lower than the top by more than this fraction of the height; the least height (m) and middle points for an answer.
OPEN_TOP_MIDDLE = 0.35
OPEN_TOP_DEPTH = 0.4
OPEN_TOP_MIN_HEIGHT_M = 0.02
OPEN_TOP_MIN_POINTS = 5


def open_top(points: np.ndarray, support_z: float, min_height: float = OPEN_TOP_MIN_HEIGHT_M) -> bool:
    """Whether the seen target ``points`` (world, m; as seen, with their mirror image where the method made one) are
    open at the top, as a bowl or a cup: the points over the middle of its footprint (within
    :data:`OPEN_TOP_MIDDLE` of the footprint's half extent, per horizontal axis, from its centre) have a median
    height lower than its top (the 90% height quantile) by more than :data:`OPEN_TOP_DEPTH` of its height above
    ``support_z``. A box, a ball or a can seen from above is highest over its middle. False for a target lower
    than ``min_height`` (m, default :data:`OPEN_TOP_MIN_HEIGHT_M`) or with fewer than :data:`OPEN_TOP_MIN_POINTS`
    points over its middle."""
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(P) < OPEN_TOP_MIN_POINTS:
        return False
    top = float(np.quantile(P[:, 2], 0.9))
    height = top - float(support_z)
    if height < min_height:
        return False
    lo, hi = P[:, :2].min(0), P[:, :2].max(0)
    middle = np.all(np.abs(P[:, :2] - (lo + hi) / 2) <= OPEN_TOP_MIDDLE * (hi - lo) / 2, axis=1)
    if middle.sum() < OPEN_TOP_MIN_POINTS:
        return False
    return bool(top - float(np.median(P[middle, 2])) > OPEN_TOP_DEPTH * height)


def near_target(points: np.ndarray, completed: np.ndarray, gap: float, shape: str = "column") -> np.ndarray:
    """Which of ``points`` ``(N, 3)`` (world) the grasp checker leaves out as the target's own: with ``shape``
    ``"column"``, those within ``gap`` (m) of the footprint of ``completed`` (the completed target's points),
    horizontally, at any height (a neighbour beside the target, in a rack, is left out with it); with
    ``"surface"``, those within ``gap`` of a completed point in 3-D (a neighbour further than ``gap`` from the
    target stays in the checker, at any height). Empty ``completed``: none."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    completed = np.asarray(completed, dtype=np.float64).reshape(-1, 3)
    if shape not in TARGET_GAP_SHAPES:
        raise PlannerInputError(f"near_target: shape is {shape!r}; use one of {', '.join(TARGET_GAP_SHAPES)}")
    if len(completed) == 0 or len(points) == 0:
        return np.zeros(len(points), dtype=bool)
    if shape == "column":
        columns = np.ascontiguousarray(completed[:, :2]).view(np.complex128).ravel()  # each (x, y) once:
        footprint = np.unique(columns).view(np.float64).reshape(-1, 2)  # the completion repeats them
        near, _ = cKDTree(footprint).query(points[:, :2], distance_upper_bound=gap)
    else:
        near, _ = cKDTree(completed).query(points, distance_upper_bound=gap)
    return np.isfinite(near)


def filtered_twins_near(obs, completed: np.ndarray, config: GeometricConfig) -> np.ndarray:
    """``(N,)`` over ``obs.points``: the target mask's pixels whose masked-median point
    (:func:`~grasp_opt.perception.cloud.masked_median_points` at ``config.masked_median_px``, the points a completion
    of filtered points is made of) lies within ``config.target_gap`` of ``completed`` (:func:`near_target`). The
    grasp checker reads the denoised cloud, whose 5 x 5 median at the target's silhouette mixes in the background
    behind it: such a pixel's denoised point can lie several centimetres off the target, beside it, where its filtered
    twin lies on it. All False without a mask, a depth image or intrinsics."""
    out = np.zeros(len(obs.points), dtype=bool)
    twins = None if config.masked_median_px is None else masked_median_points(obs, config.masked_median_px)
    if twins is None or obs.point_mask is None:
        return out
    near = near_target(twins, completed, config.target_gap, config.target_gap_shape)
    out[np.flatnonzero(obs.point_mask)[near]] = True
    return out


def body_labels(tree: cKDTree, link: float) -> np.ndarray:
    """The label of each of ``tree``'s points: the sets joined by links shorter than ``link`` (m) share one."""
    pairs = tree.query_pairs(link, output_type="ndarray")
    n = tree.n
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


#: Links shorter than this (m) join the feature index's 1 cm voxels into bodies for :func:`neighbours_of`.
NEIGHBOUR_LINK_M = 0.015
#: A body of fewer voxels than this is noise to :func:`neighbours_of` (stray and mixed pixels), not a neighbour.
NEIGHBOUR_MIN_VOXELS = 3


def neighbours_of(points: np.ndarray, voxels: np.ndarray) -> np.ndarray:
    """The ``points`` ``(N, 3)`` (world, m: the denoised cloud less the target's own, :func:`near_target`) that
    belong to a neighbour (:func:`neighbour_mask`)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return points[neighbour_mask(points, voxels)]


def neighbour_mask(points: np.ndarray, voxels: np.ndarray) -> np.ndarray:
    """Which of ``points`` ``(N, 3)`` (world, m: the denoised cloud less the target's own) belong to a neighbour: on
    a body of at least :data:`NEIGHBOUR_MIN_VOXELS` of the ``voxels`` (the feature index's 1 cm voxels, the support
    band already out; a point belongs where its nearest voxel does, and points with no voxel within
    :data:`NEIGHBOUR_LINK_M` are the support's). Bodies are the voxels joined by links shorter than
    :data:`NEIGHBOUR_LINK_M`; the smaller ones are the sensor's stray and mixed pixels."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    voxels = np.asarray(voxels, dtype=np.float64).reshape(-1, 3)
    if len(points) == 0 or len(voxels) == 0:
        return np.zeros(len(points), dtype=bool)
    tree = cKDTree(voxels)
    labels = body_labels(tree, NEIGHBOUR_LINK_M)
    solid = np.append(np.bincount(labels)[labels] >= NEIGHBOUR_MIN_VOXELS, False)  # the last: no voxel near
    _, nearest = tree.query(points, distance_upper_bound=NEIGHBOUR_LINK_M)
    return solid[nearest]


def neighbour_checker(robot, neighbours: np.ndarray, config) -> CollisionChecker | None:
    """Every link of ``robot``, fingers included, against the ``neighbours`` (world, m; :func:`neighbours_of`):
    what the open fingers must keep out of on the straight approach. None where there is no neighbour."""
    if len(neighbours) == 0:
        return None
    return clearance_checker(robot, neighbours, config, include_fingers=True)


def capped_heights(points: np.ndarray, quantile: float, radius: float) -> np.ndarray:
    """``points`` (world, m) with each height lowered to at most the ``quantile`` of the heights of the points within
    ``radius`` (m) of it horizontally (itself included; within: ``dx^2 + dy^2 <= radius^2``, as
    ``scipy.spatial.cKDTree.query_ball_point``): the range noise's highest points brought down to a robust local top,
    the rest unchanged. The quantile interpolates as ``numpy.quantile``'s default. Compiled, over a grid of
    ``radius`` cells, one point's neighbourhood at a time: time and memory stay bounded where every point has
    thousands of neighbours (a large target seen close up)."""
    p = np.array(points, dtype=np.float64).reshape(-1, 3)
    if len(p) == 0:
        return p
    if not (np.isfinite(radius) and radius > 0.0):
        raise ValueError(f"radius must be a positive distance in metres; got {radius!r}")
    grid = Grid.build(p, float(radius))
    cap = _local_quantiles(p, float(quantile), grid.points, grid.keys, grid.origin, grid.dims, grid.cell)
    p[:, 2] = np.minimum(p[:, 2], cap)
    return p


@compiled
def _select(buf, m, k):
    """The ``k``-th smallest of ``buf[:m]`` (0-based), ``buf`` reordered in place so that it stands at ``k`` with
    nothing larger before it and nothing smaller after it (Hoare's selection, the middle element as pivot)."""
    lo, hi = 0, m - 1
    while lo < hi:
        pivot = buf[(lo + hi) // 2]
        i, j = lo, hi
        while i <= j:
            while buf[i] < pivot:
                i += 1
            while buf[j] > pivot:
                j -= 1
            if i <= j:
                buf[i], buf[j] = buf[j], buf[i]
                i += 1
                j -= 1
        if k <= j:
            hi = j
        elif k >= i:
            lo = i
        else:
            break
    return buf[k]


@compiled
def _local_quantiles(p, quantile, points, keys, origin, dims, cell):
    """Per point of ``p``, the ``quantile`` of the heights of the points within ``cell`` horizontally: a
    :class:`~grasp_opt.perception.grid.Grid` of side ``cell`` over ``p`` (its sorted ``points`` and ``keys``), every
    height of the 3 x 3 columns of cells around the point's own."""
    n = p.shape[0]
    r2 = cell * cell
    out = np.empty(n)
    buf = np.empty(n)
    for i in range(n):
        xi, yi = p[i, 0], p[i, 1]
        i0 = int(np.floor((xi - origin[0]) / cell))
        j0 = int(np.floor((yi - origin[1]) / cell))
        m = 0
        for a in range(max(i0 - 1, 0), min(i0 + 2, dims[0])):
            for b in range(max(j0 - 1, 0), min(j0 + 2, dims[1])):
                base = (a * dims[1] + b) * dims[2]  # the column's cells along z: one run of keys
                start = np.searchsorted(keys, base, side="left")
                stop = np.searchsorted(keys, base + dims[2] - 1, side="right")
                for q in range(start, stop):
                    dx = points[q, 0] - xi
                    dy = points[q, 1] - yi
                    if dx * dx + dy * dy <= r2:
                        buf[m] = points[q, 2]
                        m += 1
        at = quantile * (m - 1)
        lo = int(np.floor(at))
        lo_v = _select(buf, m, lo)  # buf[:lo] <= lo_v <= buf[lo + 1 : m] after it
        hi_v = lo_v
        if lo + 1 < m:
            hi_v = buf[lo + 1]
            for q in range(lo + 2, m):
                hi_v = min(hi_v, buf[q])
        t = at - lo
        out[i] = hi_v - (hi_v - lo_v) * (1 - t) if t >= 0.5 else lo_v + (hi_v - lo_v) * t  # as NumPy interpolates
    return out


def largest_cluster(points: np.ndarray, radius: float, keep_fraction: float = 0.0) -> np.ndarray:
    """The points ``(N, 3)`` of the largest set connected by links shorter than ``radius`` (m), and of every other
    set at least ``keep_fraction`` of its size (a surface seen at a grazing angle, a plate edge-on, breaks into
    pieces as large as each other; stray and mixed pixels make small ones)."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) < 2:
        return points
    labels = body_labels(cKDTree(points), radius)
    sizes = np.bincount(labels)
    keep = np.zeros(len(sizes), dtype=bool)
    keep[sizes.argmax()] = True
    if keep_fraction > 0.0:
        keep |= sizes >= keep_fraction * sizes.max()
    return points[keep[labels]]


#: Voxels of the completion's bounding box at most for the compiled completion (one byte each); beyond, NumPy's.
MAX_COMPLETION_VOXELS = 50_000_000


def complete_to_support(points: np.ndarray, support_z: float, step: float, voxel: float) -> np.ndarray:
    """``points`` (world) and their copies straight below them down to ``support_z`` every ``step`` m, one
    point per ``voxel``: the visible surface extruded to the support. The copies are taken drop by drop (all the
    points moved down by one step, then by two, ...) and each voxel keeps the first that lands in it, in that
    order (:func:`grasp_opt.perception.cloud.voxel_downsample` of them all; compiled, without making them all)."""
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    drops = np.arange(0.0, max(0.0, float(points[:, 2].max() - support_z)) + step, step)
    lo, hi = _completion_box(points, drops, float(support_z), float(voxel))
    if (hi >= lo).all() and float(np.prod((hi - lo + 1).astype(float))) <= MAX_COMPLETION_VOXELS:
        return _complete(points, drops, float(support_z), float(voxel), lo, hi - lo + 1)
    out = []
    for dz in drops:
        q = points - [0.0, 0.0, dz]
        out.append(q[q[:, 2] > support_z])
    return voxel_downsample(np.vstack(out), voxel)


@compiled
def _completion_box(points, drops, support_z, voxel):
    """The least and largest voxel index per axis of the completion's points (``hi < lo`` for none)."""
    lo = np.full(3, np.iinfo(np.int64).max, dtype=np.int64)
    hi = np.full(3, np.iinfo(np.int64).min, dtype=np.int64)
    for d in range(drops.shape[0]):
        for p in range(points.shape[0]):
            z = points[p, 2] - drops[d]
            if z > support_z:
                k = (np.floor((points[p, 0] - 0.0) / voxel), np.floor((points[p, 1] - 0.0) / voxel),
                     np.floor(z / voxel))  # fmt: skip
                for a in range(3):
                    lo[a] = min(lo[a], np.int64(k[a]))
                    hi[a] = max(hi[a], np.int64(k[a]))
    return lo, hi


@compiled
def _complete(points, drops, support_z, voxel, lo, span):
    """The completion's points, the first per voxel in the order drop by drop, point by point."""
    seen = np.zeros(span[0] * span[1] * span[2], dtype=np.bool_)
    out = np.empty(
        (seen.shape[0] if seen.shape[0] < points.shape[0] * drops.shape[0] else points.shape[0] * drops.shape[0], 3)
    )
    n = 0
    for d in range(drops.shape[0]):
        for p in range(points.shape[0]):
            x, y, z = points[p, 0] - 0.0, points[p, 1] - 0.0, points[p, 2] - drops[d]
            if z > support_z:
                i = np.int64(np.floor(x / voxel)) - lo[0]
                j = np.int64(np.floor(y / voxel)) - lo[1]
                k = np.int64(np.floor(z / voxel)) - lo[2]
                key = (i * span[1] + j) * span[2] + k
                if not seen[key]:
                    seen[key] = True
                    out[n, 0], out[n, 1], out[n, 2] = x, y, z
                    n += 1
    return out[:n].copy()


def mirror_about_top(
    points: np.ndarray, camera_position: np.ndarray, top_quantile: float = 0.9, reference: np.ndarray | None = None
) -> np.ndarray:
    """``points`` (world) and their mirror image about the vertical plane, facing the camera, through the
    target's top (the median position along the view of the points above the ``top_quantile`` height
    quantile, of ``reference`` where given, e.g. the denoised points): a sensor sees the near half of an
    object, and the top of a dome, a ball, a box or a lying tube stands over its middle. The unseen back half
    is taken as the mirror of the seen front half."""
    points = np.asarray(points, dtype=np.float64)
    ref = points if reference is None or len(reference) < 3 else np.asarray(reference, dtype=np.float64)
    view = points[:, :2].mean(0) - np.asarray(camera_position, dtype=np.float64)[:2]
    if np.linalg.norm(view) < 1e-9:
        return points  # seen from straight above: nothing is hidden behind
    view = np.array([*(view / np.linalg.norm(view)), 0.0])
    top = ref[ref[:, 2] >= np.quantile(ref[:, 2], top_quantile)]
    plane = float(np.median(top @ view))
    along = points @ view
    mirrored = points + (2.0 * (plane - along))[:, None] * view
    return np.vstack([points, mirrored])


@dataclass(frozen=True)
class MirrorChoice:
    """The mirror plane :func:`visibility_mirror` chose (world, m): vertical, normal ``view`` (horizontal, from
    the camera towards the target), at ``offset`` along it; ``violation`` is the fraction of the moved mirrored
    points the sensor saw through (0-1). ``offset`` is None where no plane was consistent enough."""

    view: np.ndarray
    offset: float | None
    violation: float
    scanned: int
    capped: bool = False  # the chosen plane was moved nearer by ``depth_cap``


def least_violated_run(fractions: np.ndarray, slack: float) -> tuple[int, int]:
    """First and last index (inclusive) of the run of consecutive entries within ``slack`` of the least of
    ``fractions`` that holds the first least one (inf entries, planes that could not be checked, break runs)."""
    fractions = np.asarray(fractions, dtype=np.float64)
    k = int(np.argmin(fractions))
    near = fractions <= fractions[k] + slack
    lo, hi = k, k
    while lo > 0 and near[lo - 1]:
        lo -= 1
    while hi < len(near) - 1 and near[hi + 1]:
        hi += 1
    return lo, hi


def visibility_mirror(
    points: np.ndarray,
    depth: np.ndarray,
    K: np.ndarray,
    transform_camera_to_world: np.ndarray,
    probe: np.ndarray | None = None,
    tolerance: float = 0.02,
    max_violation: float = 0.15,
    step: float = 0.005,
    reach: float = 0.15,
    plane: str = "far",
    depth_median: np.ndarray | None = None,
    depth_cap: bool = False,
) -> tuple[np.ndarray, MirrorChoice]:
    """``points`` (world, the seen surface of the target) completed by their mirror image about the vertical plane
    facing the camera that the sensor's view contradicts least (the symmetry prior with a visibility check, after
    Bohg et al. 2011, "Mind the gap").

    The planes are scanned along the horizontal view direction every ``step`` m, from the nearest probe point to
    ``reach`` m beyond the farthest, and each mirrors the ``probe`` points (default ``points``; the denoised ones
    are steadier: the raw range noise, mirrored behind a silhouette, reads as a violation). A mirrored point that
    lands where the sensor looked through (its pixel's depth, 5x5 median, is more than ``tolerance`` m beyond it) is
    a violation (``depth_median``: that median of ``depth``, where the caller has it already); pixels without
    depth and points outside the image say nothing; only the points the mirror moves by more than 1 cm are
    counted. A plane too near the camera puts mirrored points in front of the seen surface; one
    too far leaves them hanging over the table the sensor saw behind the target. The plane is the far end (``plane``
    "far", the default) or the mean ("mean") of the run of planes, around the least violated one, within 2 points
    of its violated fraction. The two sides of the run are not alike: a plane too near the camera is contradicted
    only once its mirrored points come ``tolerance`` in front of the seen surface (about ``tolerance`` / 2 of
    plane error), one too far at once where the table shows behind the top, so the run's mean lies towards the
    camera (training-class scenes, wam_barrett's view, 18 plates, bowls and blocks: mean error -0.3 cm for the
    mean, +0.05 cm for the far end; the far end's absolute error 0.23 cm on plates and 0.27 cm on blocks against
    0.29 and 0.43 cm for the mean). Where that fraction exceeds
    ``max_violation`` (no plane is consistent: not a mirror-symmetric shape from this side), the points come back
    unchanged (``offset`` None). A fully seen object (a box or a plate from above) is its own mirror there.
    ``MirrorChoice.violation`` is the least violated fraction: NaN where nothing was scanned (fewer than 10
    points, or a camera within about 6 degrees of straight above them), inf where no plane had 10 mirrored
    points on pixels with depth.

    With ``depth_cap``, the plane is held at most half the larger of the probe points' extent along ``view`` and their
    width across it beyond the nearest probe point (``MirrorChoice.capped`` where that moved it): a mirror image cannot
    make a shape deeper than it is seen or wide. Without the cap, a target seen over its whole depth (a bowl tilted
    towards the camera, seen from inside) whose back is hidden by a taller neighbour admits planes far behind it,
    where nothing the sensor saw contradicts them, and the far end of their run doubles its depth."""

    if plane not in ("far", "mean"):
        raise PlannerInputError(f"visibility_mirror: plane must be 'far' or 'mean', got {plane!r}")
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    probe = points if probe is None or len(probe) < 10 else np.asarray(probe, dtype=np.float64).reshape(-1, 3)
    T = np.asarray(transform_camera_to_world, dtype=np.float64)
    K = np.asarray(K, dtype=np.float64)
    if len(points) < 10:
        return points, MirrorChoice(np.zeros(3), None, float("nan"), 0)
    view = points[:, :2].mean(0) - T[:2, 3]
    height = abs(float(T[2, 3] - points[:, 2].mean()))
    if np.linalg.norm(view) < 0.1 * max(height, 1e-3):  # seen from (nearly) straight above: no hidden back side
        return points, MirrorChoice(np.zeros(3), None, float("nan"), 0)
    view = np.array([*(view / np.linalg.norm(view)), 0.0])
    d_obs = median_depth(np.asarray(depth, dtype=np.float64)) if depth_median is None else depth_median
    h, w = d_obs.shape
    u = probe @ view
    offsets = np.arange(u.min(), u.max() + reach + 1e-9, step)
    fractions = np.full(len(offsets), np.inf)
    for k, s in enumerate(offsets):
        moved = 2.0 * (s - u)
        m = np.abs(moved) > 0.01
        if m.sum() < 10:
            continue
        cam = (probe[m] + moved[m, None] * view - T[:3, 3]) @ T[:3, :3]
        cam = cam[cam[:, 2] > 1e-3]
        px, py = np.round(project(cam, K)).astype(int).T
        inside = (px >= 0) & (px < w) & (py >= 0) & (py < h)
        d = d_obs[py[inside], px[inside]]
        seen = d > 0
        if seen.sum() >= 10:
            fractions[k] = float((d[seen] > cam[inside][seen, 2] + tolerance).mean())
    least = float(fractions.min()) if len(fractions) else float("inf")
    if not np.isfinite(least) or least > max_violation:
        return points, MirrorChoice(view, None, least, len(offsets))
    lo, hi = least_violated_run(fractions, 0.02)
    s = float(offsets[hi] if plane == "far" else offsets[lo : hi + 1].mean())
    capped = False
    if depth_cap:
        across = np.array([-view[1], view[0], 0.0])
        bound = float(u.min() + 0.5 * max(np.ptp(u), np.ptp(probe @ across)))
        capped = s > bound
        s = min(s, bound)
    mirrored = points + (2.0 * (s - points @ view))[:, None] * view
    return np.vstack([points, mirrored]), MirrorChoice(view, s, least, len(offsets), capped)


def silhouette_prism(cloud, step: float, plane_fraction: float = 0.5) -> tuple[np.ndarray, float] | None:
    """Points ``(N, 3)`` (world) standing in for a target the sensor returned no depth on, and the assumed
    depth (m); None where its mask says nothing (:func:`grasp_opt.methods.candidates.mask_proposals` finds no
    ``"mask_rays"`` estimate, or no ray stays above the support on the chosen plane). The mask's rays meet the
    support plane in the target's shadow, whose near edge is its foot and whose width across the view is its
    width; the target is taken as deep as it is wide (at most as deep as the shadow, 2-25 cm). Its silhouette is
    carried by the rays onto the vertical plane (facing the camera) ``plane_fraction`` of that depth beyond the
    foot, and extruded along the view over the whole assumed footprint, from the foot to the far side, every
    ``step`` m.

    Where the plane lies sets the height: the silhouette's top edge is the ray over the target's top, so a box is
    as high there as the ray is at its far side (``plane_fraction`` 1); at its centre (0.5) the ray is higher by
    half the depth times the ray's slope (a flat plate seen 40 degrees from above comes out about 0.4 of its width
    high); at the far side a dome comes out lower than it is."""

    prop = mask_proposals(cloud)
    if prop is None or prop.source != "mask_rays":
        return None
    if not 0.0 <= plane_fraction <= 1.0:
        raise PlannerInputError(f"silhouette_prism: plane_fraction must lie in [0, 1]; got {plane_fraction!r}")
    pool = prop.pool
    if plane_fraction != 0.5:  # ``mask_proposals`` carries the rays onto the centre plane
        origin = cloud.observation.transform_camera_to_world[:3, 3]
        centre = float(np.median((pool - origin) @ prop.view))
        plane = centre + (plane_fraction - 0.5) * prop.depth_m
        pool = origin + (pool - origin) * (plane / centre)
        pool = pool[pool[:, 2] > cloud.support_z + SUPPORT_BAND_M]
        if not len(pool):
            return None
    near, far = -plane_fraction * prop.depth_m, (1.0 - plane_fraction) * prop.depth_m
    offsets = np.arange(near, far + 1e-9, step)
    pool = voxel_downsample(pool, step)
    return (pool[None] + offsets[:, None, None] * prop.view).reshape(-1, 3), prop.depth_m


#: Added to (``wall_order`` "first") or taken from ("after") the wall pinches' priority (the negated score): their rows
#: come before or after every section grasp's.
WALL_TIER = 10.0


def by_direction(grasps: list) -> list:
    """``grasps`` (best first, each with its hand pose ``T``) reordered so that each approach line's best (the
    hand's approach direction and its position across it, to 1 cm) comes first, in their order, then each
    one's second best, and so on: a budget of inverse kinematics spreads over the lines instead of spending
    itself on the poses of one the arm cannot reach."""
    rank: dict[tuple, int] = {}
    keyed = []
    for i, g in enumerate(grasps):
        d, p = np.asarray(g.T)[:3, 0], np.asarray(g.T)[:3, 3]
        key = (*np.round(d, 3), *np.round(p - (p @ d) * d, 2))
        keyed.append((rank.get(key, 0), i, g))
        rank[key] = rank.get(key, 0) + 1
    return [g for _, _, g in sorted(keyed, key=lambda x: (x[0], x[1]))]


def standing_wall(seen: np.ndarray, config: GeometricConfig) -> bool:
    """Whether the ``seen`` points (world, m) are a standing wall the wall pinches take (``wall_grasps`` on,
    ``wall_normal``'s thickness within ``wall.max_thickness`` and its normal within :data:`STANDING_WALL_DEG` of level):
    a plate standing in a rack, whose rim a median window would move; a block lying low is not."""
    if not (config.wall_grasps and len(seen) >= 10):
        return False
    n, thickness = wall_normal(seen)
    return bool(thickness <= config.wall.max_thickness and abs(n[2]) < np.sin(np.radians(STANDING_WALL_DEG)))


@dataclass(frozen=True)
class TargetCompletion:
    """The target as ``geometric``'s rule sees it (world frame, m), before any grasp: :func:`complete_target`.

    - ``target``: the target's points above the support the rule starts from (raw or denoised per ``raw_points``,
      masked-median filtered where ``masked_median`` is True; the silhouette prism's where ``silhouette`` is set);
    - ``seen``: their largest cluster (and the clusters kept with it), None where fewer than 10 points are left;
    - ``rule_points``: ``seen`` with the mirrored back half where a mirror plane was found (``mirror``);
    - ``completed``: ``rule_points`` extruded down to the support, on the ``voxel`` grid (None: no target);
    - ``base``: the support plane's height (z, m) the completion stands on; ``masked_median``: the filter was used;
    - ``silhouette``: ``(points, assumed depth in m)`` where the target had no depth (:func:`silhouette_prism`);
    - ``mirror``: the :class:`MirrorChoice` of :func:`visibility_mirror` (None where it did not run);
    - ``mirrored``: whether the visibility mirror applies to this observation (the denoised retry mirrors too);
    - ``denoised``: the denoised target points above the support; ``probe``: their largest cluster, where the
      mirror probed with it (None otherwise).
    """

    target: np.ndarray
    seen: np.ndarray | None
    rule_points: np.ndarray | None
    completed: np.ndarray | None
    base: float
    masked_median: bool
    silhouette: tuple[np.ndarray, float] | None
    mirror: MirrorChoice | None
    mirrored: bool
    denoised: np.ndarray
    probe: np.ndarray | None


def _mirror(points: np.ndarray, cloud: PreparedCloud, probe: np.ndarray | None, cfg: GeometricConfig):
    """:func:`visibility_mirror` of ``points`` in ``cloud``'s depth image with ``cfg``'s settings; the depth cap
    (``mirror_depth_cap``) not for a :func:`standing_wall` (a plate standing in a rack, seen along its plane, is far
    deeper than it is seen or wide)."""
    obs = cloud.observation
    return visibility_mirror(
        points,
        obs.depth,
        obs.K,
        obs.transform_camera_to_world,
        probe,
        cfg.mirror_tolerance,
        cfg.mirror_max_violation,
        plane=cfg.mirror_plane,
        depth_median=cloud.depth_median,
        depth_cap=cfg.mirror_depth_cap and not standing_wall(points, cfg),
    )


def complete_target(cloud: PreparedCloud, robot: Robot, config: GeometricConfig | None = None) -> TargetCompletion:
    """The target of a prepared observation (:class:`~grasp_opt.perception.cloud.PreparedCloud`) as ``geometric``'s
    rule completes it for ``robot``'s hand (the masked median applies per ``masked_median_scope``): the points it
    starts from, the cluster it keeps, the mirrored back half and the completion down to the support
    (:class:`TargetCompletion`). :class:`GeometricGrasps` searches its sections on it; a benchmark can set it
    against the true shape. Uses the observation only."""
    cfg = config or GeometricConfig()
    support = cloud.support_z
    target = cloud.target_points
    obs = cloud.observation
    if cfg.raw_points:
        target = obs.points if obs.point_mask is None else obs.points[obs.point_mask]
    floor = (support if support is not None else float(target[:, 2].min() if len(target) else 0.0)) + (
        cfg.above_support
    )
    target = target[target[:, 2] > floor] if len(target) else target
    median_used = False  # the filtered points, unless the raw ones show a thin wall the median would erase
    scoped = cfg.masked_median_scope == "all" or hand_table(robot, tripod=True) is None
    if cfg.raw_points and cfg.masked_median_px is not None and scoped:
        filtered = None
        opened = open_top(target, floor - cfg.above_support)
        if opened and cfg.open_top_filtered:  # the filtered points must be open at the top too
            filtered = masked_median_points(obs, cfg.masked_median_px)
            if filtered is not None:
                opened = open_top(filtered[filtered[:, 2] > floor], floor - cfg.above_support, min_height=0.0)
        if not opened and not standing_wall(target, cfg):
            filtered = masked_median_points(obs, cfg.masked_median_px) if filtered is None else filtered
            if filtered is not None:
                target, median_used = filtered[filtered[:, 2] > floor], True
    base = floor - cfg.above_support
    silhouette = None
    if len(target) < 10 and cfg.dark_targets and support is not None:
        silhouette = silhouette_prism(cloud, cfg.extrude_step, cfg.dark_plane_fraction)  # no depth: its silhouette
        if silhouette is not None:
            target = silhouette[0]
    denoised = cloud.target_points  # the denoised target above the support: a steadier surface
    denoised = denoised[denoised[:, 2] > floor] if len(denoised) else denoised
    vmirror = cfg.visibility_mirror and not cfg.mirror and silhouette is None
    vmirror = bool(vmirror and obs.depth is not None and obs.K is not None)
    if len(target) < 10:
        return TargetCompletion(target, None, None, None, base, median_used, silhouette, None, vmirror, denoised, None)
    obj = largest_cluster(target, cfg.cluster_radius, cfg.cluster_keep_fraction) if silhouette is None else target
    seen = obj
    probe = None  # the denoised points' largest cluster, made once: it probes the mirror planes
    mirror_choice = None
    if cfg.mirror and silhouette is None:
        obj = mirror_about_top(obj, cloud.camera_position, cfg.top_quantile, denoised)
    if vmirror:  # one completion at a time: ``mirror`` (off by default) replaces this one when set
        probe = largest_cluster(denoised, cfg.cluster_radius, cfg.cluster_keep_fraction)
        obj, mirror_choice = _mirror(obj, cloud, probe, cfg)
    completed = complete_to_support(obj, base, cfg.extrude_step, cfg.voxel)
    return TargetCompletion(
        target, seen, obj, completed, base, median_used, silhouette, mirror_choice, vmirror, denoised, probe
    )


class GeometricGrasps(GraspMethod):
    name = "geometric"
    summary = "top-down pinch/tripod grasps of the observed target completed to the support, by a geometric rule"

    def __init__(self, config: GeometricConfig | None = None):
        self.config = config or GeometricConfig()

    def _lift_test(self, grasps: list, report: dict, key: str) -> list:
        """``grasps`` without those whose contacts cannot carry the object up (``lift_test``: a lift capacity,
        :func:`~grasp_opt.methods.section_grasps.lift_capacity` at ``friction``, of at most ``min_lift_capacity``:
        fingertips on a surface facing up more steeply than the friction angle slide up it when the hand lifts);
        ``report[key]`` counts those dropped."""
        cfg = self.config
        if not cfg.lift_test or not grasps:
            return grasps
        kept = [g for g in grasps if g.lift_capacity(cfg.friction) > cfg.min_lift_capacity]
        report[key] = len(grasps) - len(kept)
        return kept

    def _section_search(self, robot, seen: np.ndarray, completed: np.ndarray, base: float, report: dict) -> list:
        """The rule's section grasps of the ``seen`` points completed to ``completed`` over the support at ``base``
        (:func:`section_grasps` on :meth:`_rule_objects`, with :meth:`_rim_depth`); ``report`` receives the search's
        counts."""
        cfg = self.config
        rule_obj, tripod_obj = self._rule_objects(robot, seen, completed, base)
        rim = self._rim_depth(seen, base, report)
        face = cfg.pinch_face_weight if hand_table(robot, tripod=True) is None else 0.0
        axes = footprint_rectangle_axes(seen) if face > 0.0 and cfg.pinch_face_axes == "seen_rectangle" else None
        return section_grasps(
            robot,
            rule_obj,
            cfg.friction,
            base,
            cfg.max_sections,
            report,
            tripod_obj,
            rim,
            cfg.pinch_width_slack,
            face,
            axes,
        )

    def _rim_depth(self, seen: np.ndarray, base: float, report: dict) -> float | None:
        """``rim_contact_depth`` where it is set and the ``seen`` points are :func:`open_top` over the support at
        ``base``, else None; ``report["open_top"]`` says which."""
        depth = self.config.rim_contact_depth
        if depth is None:
            return None
        report["open_top"] = open_top(seen, base)
        return depth if report["open_top"] else None

    def _rule_objects(
        self, robot, seen: np.ndarray, completed: np.ndarray, base: float
    ) -> tuple[PointObject, PointObject | None]:
        """The section rule's object and its tripod's (None: the same): the ``completed`` points, or with
        ``top_cap_quantile`` the completion of the ``seen`` points' :func:`capped_heights`, for every grasp
        (``top_cap_scope`` "all") or the tripod's only ("tripod"; none for a hand without a tripod). The grasp
        checker still leaves out the points near ``completed``."""
        cfg = self.config
        no_tripod = cfg.top_cap_scope == "tripod" and hand_table(robot, tripod=True) is None
        if cfg.top_cap_quantile is None or no_tripod:
            return PointObject.from_points(completed), None
        capped = capped_heights(seen, cfg.top_cap_quantile, cfg.top_cap_radius)
        capped_obj = PointObject.from_points(complete_to_support(capped, base, cfg.extrude_step, cfg.voxel))
        if cfg.top_cap_scope == "all":
            return capped_obj, None
        return PointObject.from_points(completed), capped_obj

    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        t = time.perf_counter()
        cfg = self.config
        r = ctx.robot
        names = ctx.model.grasp_score.feature_names
        view = complete_target(ctx.cloud, r, cfg)
        silhouette, mirror_choice, base = view.silhouette, view.mirror, view.base
        thetas, poses, priority, seeds, backoff, refinable, row_grasps = [], [], [], [], [], [], []
        rejected = {"no_target": 0, "no_section_grasp": 0, "ik": 0, "collision": 0}
        grasps = []
        grasp_checker = ctx.checker
        others = None  # the cloud less the target's own points, once the target is completed
        denoised_retry = False
        sections: dict = {"masked_median": view.masked_median}
        completed, seen_points = view.completed, view.seen
        if view.completed is None:
            rejected["no_target"] += 1
        else:
            obj, denoised, probe = view.rule_points, view.denoised, view.probe
            vmirror = view.mirrored

            def mirrored(points):
                return _mirror(points, ctx.cloud, probe, cfg)

            grasps = self._section_search(r, obj, completed, base, sections)
            if not grasps and cfg.denoised_retry and cfg.raw_points and silhouette is None and len(denoised) >= 10:
                # the raw range noise spreads a target along the view; its denoised points are thinner
                if probe is None:
                    probe = largest_cluster(denoised, cfg.cluster_radius, cfg.cluster_keep_fraction)
                den = mirrored(probe)[0] if vmirror else probe
                retry = complete_to_support(den, base, cfg.extrude_step, cfg.voxel)
                retry_sections: dict = {}
                grasps = self._section_search(r, den, retry, base, retry_sections)
                sections["retry"] = retry_sections
                if grasps:
                    completed, denoised_retry = retry, True
            grasps = self._lift_test(grasps, sections, "lift_rejected")
            if cfg.side != "off" and (cfg.side == "merge" or not grasps):
                side = side_grasps(r, PointObject.from_points(completed), base, cfg.side_weight, sections)
                side = self._lift_test(side, sections, "side_lift_rejected")
                grasps = sorted(grasps + side, key=lambda g: g.score)
            if not grasps:
                rejected["no_section_grasp"] += 1
            pts = ctx.cloud.points
            own = near_target(pts, completed, cfg.target_gap, cfg.target_gap_shape)
            if cfg.own_pixels_by_twin and view.masked_median and not denoised_retry:
                own |= filtered_twins_near(ctx.cloud.observation, completed, cfg)
            off_target = ~own
            others = pts[off_target]
            grasp_checker = clearance_checker(r, others, ctx.config, include_fingers=ctx.config.fingers_clear_at_grasp)
        ctx.timings["section_grasps"] = time.perf_counter() - t
        t = time.perf_counter()
        tol = np.radians(cfg.rotation_tolerance_deg)
        seen: list[np.ndarray] = []
        turned = 0  # rows placed as their grasp's half-turn twin (``solve_grasp_ik``)

        def place(grasps, offset: int, max_ik: int) -> None:
            """IK for the best ``max_ik`` of ``grasps`` (seeds from ``ctx.seed + offset``); the reachable ones
            clear of the grasp checker become rows."""
            nonlocal turned
            tried = 0
            for k, g in enumerate(grasps):
                if tried >= max_ik:
                    break
                if any(np.allclose(g.T, s, atol=1e-6) for s in seen):
                    continue
                seen.append(g.T)
                tried += 1
                ik = solve_grasp_ik(
                    r, g.T, g.hand_values, ctx.seed + offset + k, cfg.position_tolerance, tol, cfg.half_turn_twins
                )
                if ik is None:
                    rejected["ik"] += 1
                    continue
                if ik.twin:  # the row's grasp is the twin: the rule's re-checks compare moved poses with it
                    g = dataclasses.replace(g, T=ik.transform_hand_to_world)
                if grasp_checker.check(ik.theta, stop_at_first=True).in_collision:
                    rejected["collision"] += 1
                    continue
                T_hand = r.hand_pose(ik.theta)
                thetas.append(ik.theta)
                poses.append(T_hand)
                priority.append(-g.score)
                seeds.append(ctx.seed + offset + k)
                bounded = g.tripod or cfg.backoff_scope == "all" or (cfg.backoff_scope == "cradle" and _no_cradle(g))
                backoff.append(cfg.tripod_backoff if bounded and cfg.tripod_backoff is not None else np.inf)
                refinable.append(cfg.refine_tripod or not g.tripod)
                row_grasps.append(g)
                turned += ik.twin

        n_wall = 0
        walls: list = []
        if cfg.wall_grasps and completed is not None:  # a thin target: its wall pinches
            wall_report: dict = {}
            walls = wall_grasps(r, PointObject.from_points(completed), seen_points, base, cfg.wall, wall_report)
            sections["wall"] = wall_report | {"grasps": len(walls)}
        if walls and cfg.wall_order == "first":  # their rows above every section grasp's
            place(by_direction(walls), 0, cfg.wall_max_ik)
            n_wall = len(thetas)
            priority[:] = [p + WALL_TIER for p in priority]
        place(grasps, len(seen), cfg.max_ik)
        if walls and cfg.wall_order == "after":  # their rows below every section grasp's: tried where none has a path
            n_sections = len(thetas)
            place(by_direction(walls), len(seen), cfg.wall_max_ik)
            n_wall = len(thetas) - n_sections
            priority[n_sections:] = [p - WALL_TIER for p in priority[n_sections:]]
        ctx.timings["ik"] = time.perf_counter() - t
        n = len(thetas)
        if n:  # the rows' straight approach is checked without the target's points; a fallback keeps the cloud
            ctx.checker = grasp_checker
            if others is not None and (cfg.fingers_clear_on_approach or cfg.score_without_neighbours):
                mask = neighbour_mask(others, ctx.cloud.index.points)
                if cfg.fingers_clear_on_approach:  # the fingers too, against the neighbours
                    ctx.approach_checker = neighbour_checker(r, others[mask], ctx.config)
                if cfg.score_without_neighbours and mask.any():  # the score's view: the target alone on the table
                    alone = np.ones(len(pts), dtype=bool)
                    alone[np.flatnonzero(off_target)[mask]] = False
                    ctx.score_index = CloudIndex(pts[alone], support_z=ctx.cloud.support_z)
        theta = np.array(thetas).reshape(n, r.dof)
        T = np.array(poses).reshape(n, 4, 4)
        if n:
            t = time.perf_counter()
            dirs = np.array([r.closing_directions(th) for th in theta])
            tips = np.array([r.fingertip_positions(th) for th in theta])
            F = compute_features(ctx.cloud.index, T[:, :3, 3], T[:, :3, :3], dirs, ctx.hand, tips)
            lp_cloud = ctx.model.grasp_score.log_prob(F)
            lp_image = ctx.model.image_weight * ctx.image.log_prob(T[:, :3, 3])
            ctx.timings["features"] = time.perf_counter() - t
        else:
            F, lp_cloud, lp_image = np.zeros((0, len(names))), np.zeros(0), np.zeros(0)
        reason = None
        if not n:
            reason = (
                "the target mask selects fewer than 10 points above the support"
                if rejected["no_target"]
                else "no top-down section of the observed target fits the hand"
                if rejected["no_section_grasp"]
                else f"none of the {len(seen)} best section grasps can be reached clear of the cloud "
                f"({rejected['ik']} unreachable (IK), {rejected['collision']} in collision)"
            )
        if not n and cfg.fallback:
            out = PaperSampling().propose(ctx, candidates)
            out.diagnostics["fallback"] = {"method": "paper", "why": reason, "rejected": rejected,
                                           "section_grasps": len(grasps),
                                           "silhouette": silhouette is not None}  # fmt: skip
            out.diagnostics["sections"] = sections
            out.method = self.name  # the method asked for (the records name it); ``fallback`` names who answered
            out.fallback = "paper"
            if out.reason is not None:
                out.reason = f"{reason}; the fallback to the paper's sampler: {out.reason}"
            return out
        diagnostics = {} if silhouette is None else {"dark_target": {"assumed_depth_m": silhouette[1]}}
        diagnostics["sections"] = sections
        if denoised_retry:
            diagnostics["denoised_retry"] = True
        if n_wall:
            diagnostics["wall_grasps"] = n_wall
        if turned:
            diagnostics["half_turn_twins"] = turned
        if mirror_choice is not None:
            v = mirror_choice.violation
            diagnostics["mirror"] = {"offset_m": mirror_choice.offset, "violation": v if np.isfinite(v) else None,
                                     "planes_scanned": mirror_choice.scanned,
                                     "capped": mirror_choice.capped}  # fmt: skip
        return ScoredGrasps(
            self.name,
            theta,
            T,
            lp_cloud,
            lp_image,
            F,
            names,
            candidates,
            ctx,
            len(seen),
            rejected,
            path_seeds=np.array(seeds, dtype=int),
            max_plan_attempts=None,
            reason=reason,
            priority=np.array(priority, dtype=float),
            diagnostics=diagnostics,
            max_backoff_m=np.array(backoff, dtype=float),
            refinable=np.array(refinable, dtype=bool),
            cause="no_target" if rejected["no_target"] and not n else None,
            moved_row_check=self._rule_recheck(r, row_grasps, base) if self._rechecks(r) and n else None,
        )

    def _rechecks(self, robot) -> bool:
        """Whether a refinement's steps are re-checked by the rule for ``robot``'s hand (any of the re-checks set,
        within ``rule_recheck_scope``)."""
        cfg = self.config
        if cfg.rule_recheck_scope == "pinch" and hand_table(robot, tripod=True) is not None:
            return False
        slack_set = cfg.rule_arm_slack is not None or cfg.rule_rise_slack is not None
        return slack_set or cfg.rule_closure_required or cfg.rule_lift_recheck

    def _rule_recheck(self, robot, row_grasps: list, base: float):
        """The rows' own test of a moved configuration: the rule's checks of the row's grasp at the moved hand pose
        (:func:`~grasp_opt.methods.section_grasps.recheck_at`): the hand at most ``rule_rise_slack`` above the
        grasp's, its torque arm within ``rule_arm_slack`` of the grasp's, its closure (``rule_closure_required``),
        its lift test (``rule_lift_recheck``; not for the wall pinches, which the rule does not lift-test)."""
        cfg = self.config

        def check(row: int, theta: np.ndarray) -> str | None:
            g = row_grasps[row]
            lift = cfg.min_lift_capacity if cfg.rule_lift_recheck and g.kind != "wall" else None
            T = robot.hand_pose(theta)
            return recheck_at(
                robot,
                g,
                T,
                base,
                cfg.friction,
                lift,
                arm_slack_m=cfg.rule_arm_slack,
                closure_required=cfg.rule_closure_required,
                rise_slack_m=cfg.rule_rise_slack,
            )

        return check


class GeometricSide(GeometricGrasps):
    """``geometric_side``: ``geometric`` with the side family (:mod:`grasp_opt.methods.side_grasps`: level and, for a
    5-dof arm, tilted approaches) ranked with the top-down grasps (``GeometricConfig.side`` "merge")."""

    name = "geometric_side"
    summary = "geometric with level and tilted approaches (side grasps) ranked with the top-down ones"

    def __init__(self, config: GeometricConfig | None = None):
        super().__init__(config or GeometricConfig(side="merge"))
