"""Random sampling of "likely" configurations around candidate hand centres (the paper's inference).

Around each candidate centre p with surface normal n (towards the camera), a sample draws:

- an approach direction a inside a cone of ``approach_cone_deg`` around -n (against the local surface),
  or, for a fraction ``top_down_fraction`` of the samples, around the world's -z (from above);
- for an arm whose metadata says ``arm_orientation: "vertical_plane"`` (the Katana's 5 dofs: a first joint
  about the base's z axis, then joints perpendicular to it that keep the arm in one vertical plane, and a
  roll), a projected onto the plane through the base's z axis
  and p, the only approaches such an arm reaches (``reachable_approach``; without it most 5-dof samples fail
  IK);
- a rotation about a: for a fraction ``aligned_fraction`` of the samples, the closing axis along the
  direction of least extent of the target around p (the candidate's covariance projected on the plane
  normal to a; the paper's insight that fingers should close along the small-variance direction), turned
  by a uniform +-``aligned_jitter_deg``; otherwise uniform in [0, 2 pi);
- a finger pre-shape, uniform in the hand metadata's ``preshape`` ranges (the ``open`` value elsewhere);
- the grasp depth from the observed target (``fit_to_target``, the default): the target's observed points
  (the planner passes the target mask's points; without them the cloud's points within ``section_radius``
  of p) in the fingers' band (the hand's lateral half extent plus ``band_margin`` about the plane through p
  spanned by the approach and the closing axis) form the section the fingers pass around. Its observed
  extent along a, binned every ``depth_bin`` m, gives the width across the closing axis per depth; the
  deepest fingertip (at the drawn pre-shape, from forward kinematics in the hand frame) goes to just below the
  widest visible section (the deepest bin within ``widest_fraction`` of the largest width, + ``depth_bin``
  / 2) but no deeper than the middle of the observed extent, plus a uniform +-``depth_window`` / 2. The hand
  centre is moved along the closing axis to the middle of the section (an enclosing grasp). A configuration
  whose fingertips do not bracket the section with ``opening_margin`` on each side (the opening narrower
  than the target's observed width across the closing axis) is rejected before IK (``narrow``), and so is
  one whose closing fingertips do not move against each other along the closing axis (within
  ``opposition_deg``: ``not_opposed``, e.g. the BarrettHand's spread turned far) or never reach the section
  (``no_contact``); up to ``preshape_draws`` pre-shapes (and, when narrow, rotations about a) are drawn
  before a sample counts as rejected. With no observed section (a target without depth) the depth is
  uniform in ``depth_range`` from p, as before.

The fingers' clearance from the cloud at the pre-grasp is the planner's path check (every link, fingers
included); at the grasp it is :attr:`grasp_opt.PlannerConfig.fingers_clear_at_grasp`, off by default: it
rejects many feasible samples without raising the floating-hand success (docs/decisions.md).

Inverse kinematics then places the hand (arm joints only). A sample is kept when IK lands within 5 mm of
the centre and 20 degrees of the approach (the other rotation axes count too for arms of 6 or more dofs),
no fingertip lies below the support plane (nor the hand centre within ``support_tolerance`` of it), the
nearest cloud point to a fingertip or the hand centre lies within ``max_finger_gap`` (the finger-to-
object gap bound of the hand metadata), and the non-finger links are clear of the cloud (an octree with
``collision_margin``) and of each other. Every draw comes from the caller's generator.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from grasp_opt.hand_frame import RollsAbout, hand_rotation
from grasp_opt.methods.candidates import Candidates
from grasp_opt.methods.section_profile import (
    OPENING_NARROW,
    OPENING_NOT_OPPOSED,
    opening_test,
    section_edges,
    section_profile,
)
from grasp_opt.perception.cloud import CloudIndex
from kinematics import CollisionChecker, Robot, solve_ik

__all__ = ["ClosingPath", "SamplerConfig", "Samples", "sample_configurations"]


@dataclass(frozen=True)
class SamplerConfig:
    approach_cone_deg: float = 35.0
    top_down_fraction: float = 0.4
    aligned_fraction: float = 0.6
    aligned_jitter_deg: float = 15.0
    depth_range: tuple[float, float] = (-0.01, 0.03)  # [m] along the approach, + = deeper (no observed section)
    fit_to_target: bool = True  # depth, centring and opening from the target's observed section
    section_radius: float = 0.2  # [m] cloud points around p taken as the target when no target points are given
    band_margin: float = 0.01  # [m] added to the hand's lateral half extent for the section band
    depth_bin: float = 0.01  # [m] depth bins of the section
    widest_fraction: float = 0.95  # bins within this fraction of the largest width count as widest
    max_contact_fraction: float = 0.75  # the contacts no deeper than this fraction of the observed extent
    depth_window: float = 0.015  # [m] fingertip depth spread about the chosen depth
    opening_margin: float = 0.01  # [m] fingertips beyond the section's edges across the closing axis
    opposition_deg: float = 30.0  # [deg] a fingertip's closing motion may leave the closing axis by this much
    preshape_draws: int = 8  # pre-shapes (and, when too narrow, rotations about a) drawn per sample before IK
    closing_steps: int = 25  # fingertip positions along the closing, for the contact depth
    position_tolerance: float = 0.005  # [m]
    approach_tolerance_deg: float = 20.0
    support_tolerance: float = 0.005  # [m] fingertips may not go deeper below the support, nor the centre
    ik_restarts: int = 1
    ik_iterations: int = 40
    reachable_approach: bool = True  # 5-dof arms: approaches in the arm's vertical plane through the centre


def _in_arm_plane(a: np.ndarray, p: np.ndarray, transform_base_to_world: np.ndarray) -> np.ndarray:
    """``a`` projected onto the plane through the base's z axis and the point ``p`` (world), unit; ``a`` itself
    where the plane is undefined (p on the axis) or ``a`` is nearly its normal."""
    z, o = transform_base_to_world[:3, 2], transform_base_to_world[:3, 3]
    n = np.cross(z, p - o)
    if np.linalg.norm(n) < 1e-6:
        return a
    n /= np.linalg.norm(n)
    b = a - (a @ n) * n
    return b / np.linalg.norm(b) if np.linalg.norm(b) > 0.2 else a


@dataclass
class Samples:
    theta: np.ndarray  # (S, dof)
    candidate: np.ndarray  # (S,) index of the candidate each sample belongs to
    transform_hand_to_world: np.ndarray  # (S, 4, 4)
    directions: np.ndarray  # (S, J, 3)
    fingertips: np.ndarray  # (S, K, 3)
    attempted: int = 0
    rejected: dict = field(default_factory=dict)  # reason -> count

    def __len__(self) -> int:
        return len(self.theta)


def _cone(axis: np.ndarray, half_angle: float, rng: np.random.Generator) -> np.ndarray:
    """A unit vector uniform on the spherical cap of ``half_angle`` (rad) around ``axis``."""
    cos_t = rng.uniform(np.cos(half_angle), 1.0)
    phi = rng.uniform(0, 2 * np.pi)
    R = hand_rotation(axis / np.linalg.norm(axis), 0.0)
    s = np.sqrt(1 - cos_t**2)
    return R @ np.array([cos_t, s * np.cos(phi), s * np.sin(phi)])


def _rotation_about(rolls: RollsAbout, candidates: Candidates, i: int, cfg: SamplerConfig, rng, memo: dict):
    """Hand rotation with approach ``rolls.approach``: closing along the target's least extent, or uniform.
    ``memo`` (one per approach) keeps the least-extent roll, which depends on the approach alone."""
    covs = candidates.covariances
    if covs is not None and rng.random() < cfg.aligned_fraction and np.trace(covs[i]) > 0:
        if "aligned" not in memo:
            a = rolls.approach
            P = np.eye(3) - np.outer(a, a)
            w, v = np.linalg.eigh(P @ covs[i] @ P)
            b = v[:, 1]  # v[:, 0] is ~a (zero variance after projection); v[:, 1] the least in-plane extent
            R0 = rolls.at(0.0)
            memo["aligned"] = np.arctan2(b @ R0[:, 2], b @ R0[:, 1])
        roll = memo["aligned"] + np.radians(rng.uniform(-1, 1) * cfg.aligned_jitter_deg)
        return rolls.at(roll + (np.pi if rng.random() < 0.5 else 0.0))
    return rolls.at(rng.uniform(0, 2 * np.pi))


class ClosingPath:
    """Fingertip positions in the hand frame (x approach, y closing, z lateral) while the closing dofs move
    together from a pre-shape ``hand`` to their ``closed`` values in ``steps`` rows (row 0: the pre-shape), from
    forward kinematics (independent of the arm joints) on demand: :attr:`ends` (rows 0 and -1, what the
    opening and opposition tests of :func:`fit_grasp_to_section` need) first, :attr:`rows` (every row, for the
    contact depth) only when asked. Most pre-shapes a sampler draws fail those tests (the Katana's: 7 of 8
    draws), so most paths cost two FK calls, not ``steps``. Each row is its own FK call: the values are those
    of :func:`closing_tips_in_hand` exactly."""

    def __init__(self, robot: Robot, hand: np.ndarray, steps: int = 25, memo: dict | None = None):
        meta = robot.metadata
        self._hand = np.asarray(hand, dtype=np.float64)
        self._closed = np.array([d.closed if d.closing else h for d, h in zip(meta.hand_dofs, self._hand, strict=True)])
        self._robot = robot
        self._steps = steps
        self._memo = memo
        self._ends: np.ndarray | None = None
        self._rows: np.ndarray | None = None

    def _hand_rows(self, t: np.ndarray) -> np.ndarray:
        return self._hand + t[:, None] * (self._closed - self._hand)  # t = 0 ... 1: np.linspace(0, 1, steps)

    @property
    def ends(self) -> np.ndarray:
        """Rows 0 (the pre-shape) and -1 (closed), ``(2, K, 3)``. The closed row's tips are looked up in
        ``memo`` (keyed by the row's values; a sampler passes one dict per plan): many pre-shapes close to the
        same row (all of the Katana's)."""
        if self._ends is None:
            hand = self._hand
            closed_row = hand + 1.0 * (self._closed - hand)  # rows 0 and -1 of _hand_rows(linspace(0, 1, steps))
            key = closed_row.tobytes()
            closed = None if self._memo is None else self._memo.get(key)
            if closed is None:
                tips = self._robot.fingertips_in_hand(np.stack([hand, closed_row]))
                if self._memo is not None:
                    self._memo[key] = tips[1]
            else:
                tips = np.empty((2, *closed.shape))
                tips[0], tips[1] = self._robot.fingertips_in_hand(hand[None])[0], closed
            self._ends = tips
        return self._ends

    @property
    def rows(self) -> np.ndarray:
        """Every row, ``(steps, K, 3)``."""
        if self._rows is None:
            middle = self._robot.fingertips_in_hand(self._hand_rows(np.linspace(0.0, 1.0, self._steps))[1:-1])
            self._rows = np.concatenate([self.ends[:1], middle, self.ends[1:]])
        return self._rows


def closing_tips_in_hand(robot: Robot, hand: np.ndarray, steps: int = 25) -> np.ndarray:
    """Fingertip positions ``(steps, K, 3)`` in the hand frame (x approach, y closing, z lateral) while the
    closing dofs move together from ``hand`` to their ``closed`` values (row 0: the pre-shape), from forward
    kinematics (independent of the arm joints): :attr:`ClosingPath.rows`."""
    return ClosingPath(robot, hand, steps).rows


def _target_pool(index: CloudIndex, target: np.ndarray | None, p: np.ndarray, radius: float) -> np.ndarray:
    """The observed target points (world) for the section at candidate ``p``: ``target`` above the support
    band when given, else the index's points within ``radius`` of ``p``."""
    if target is not None and len(target):
        pts = np.asarray(target, float)
        if index.support_z is not None:
            pts = pts[pts[:, 2] > index.support_z + 0.01]
        return np.ascontiguousarray(pts)
    return index.points[index.tree.query_ball_point(p, radius)]


def fit_grasp_to_section(
    pool: np.ndarray,
    p: np.ndarray,
    R: np.ndarray,
    tips: np.ndarray | ClosingPath,
    lateral_half: float,
    cfg: SamplerConfig,
    rng: np.random.Generator,
) -> tuple[np.ndarray | None, str]:
    """The hand centre (world) for hand rotation ``R`` (columns approach, closing, lateral) around candidate
    ``p`` from the observed section of ``pool`` (see the module docstring) and the fingertips' closing
    paths ``tips`` (:func:`closing_tips_in_hand`, or a :class:`ClosingPath`: its rows are computed only for
    a pre-shape that passes the opening and opposition tests), with ``"ok"``; or None with the reason:
    ``"no_section"`` (fewer than 3 points in the band), ``"narrow"`` (the open fingertips do not bracket the
    section with ``cfg.opening_margin``), ``"no_contact"`` (a fingertip closes fully without reaching the section),
    ``"not_opposed"`` (a fingertip's closing motion across the approach leaves the closing axis by more than
    ``cfg.opposition_deg``: the fingers would not squeeze against each other)."""
    u, v, top, contact = section_profile(
        pool, p, R, lateral_half + cfg.band_margin, cfg.depth_bin, cfg.widest_fraction, cfg.max_contact_fraction
    )
    if len(u) < 3:
        return None, "no_section"
    contact += rng.uniform(-0.5, 0.5) * cfg.depth_window
    v_mean, v_min, v_max = section_edges(u, v, contact + cfg.depth_bin)  # the part the fingers pass around
    lo, hi = v_min - v_mean, v_max - v_mean
    mid = v_mean + 0.5 * (lo + hi)
    lo, hi = lo - 0.5 * (lo + hi), hi - 0.5 * (lo + hi)  # the section's edges relative to the centred hand
    m = cfg.opening_margin
    ends = tips.ends if isinstance(tips, ClosingPath) else np.asarray(tips)[[0, -1]]  # a fancy index: a copy
    test = opening_test(ends, lo, hi, m, np.cos(np.radians(cfg.opposition_deg)))
    if test == OPENING_NOT_OPPOSED:
        return None, "not_opposed"
    if test == OPENING_NARROW:
        return None, "narrow"
    y0 = ends[0, :, 1]
    tips = tips.rows if isinstance(tips, ClosingPath) else tips
    depths = []
    for j in range(tips.shape[1]):
        side = 1.0 if y0[j] > 0 else -1.0
        edge = hi if side > 0 else lo
        reached = np.flatnonzero(side * tips[:, j, 1] <= side * edge + 0.5 * m)
        if not len(reached):
            return None, "no_contact"
        depths.append(tips[reached[0], j, 0])
    return p + (contact - float(np.mean(depths))) * R[:, 0] + mid * R[:, 1], "ok"


def sample_configurations(
    robot: Robot,
    index: CloudIndex,
    checker: CollisionChecker,
    candidates: Candidates,
    n_samples: int,
    rng: np.random.Generator,
    config: SamplerConfig | None = None,
    target: np.ndarray | None = None,
) -> Samples:
    """Draw ``n_samples`` attempts round-robin over the candidates; return the kept configurations.
    ``target``: the target's observed points ``(N, 3)`` (world; the planner passes the target mask's), for
    the section the depth and opening come from; None takes the cloud's points around each candidate."""
    cfg = config or SamplerConfig()
    meta = robot.metadata
    lo, hi = meta.preshape_bounds()
    full_rotation = meta.orients_freely
    planar = cfg.reachable_approach and meta.arm_orientation == "vertical_plane"
    cone = np.radians(cfg.approach_cone_deg)
    cos_tol = np.cos(np.radians(cfg.approach_tolerance_deg))
    warm: dict[int, np.ndarray] = {}
    kept_theta, kept_cand, kept_T, kept_dirs, kept_tips = [], [], [], [], []
    rejected = {"narrow": 0, "no_contact": 0, "not_opposed": 0, "ik": 0, "support": 0, "gap": 0, "collision": 0}
    K = len(candidates.points)
    lateral_half = float(np.max(np.abs(meta.enclosed_volume.lateral)))
    pools = [_target_pool(index, target, candidates.points[i], cfg.section_radius) for i in range(K)]
    closed_tips: dict = {}  # ClosingPath's memo of the closed rows' fingertips
    for s in range(n_samples if K else 0):
        i = s % K
        p, n = candidates.points[i], candidates.normals[i]
        axis = np.array([0.0, 0.0, -1.0]) if rng.random() < cfg.top_down_fraction else -n
        a = _cone(axis, cone, rng)
        if planar:
            a = _in_arm_plane(a, p, robot.transform_base_to_world)
        T = np.eye(4)
        rolls, memo = RollsAbout(a), {}
        T[:3, :3] = _rotation_about(rolls, candidates, i, cfg, rng, memo)
        hand = rng.uniform(lo, hi)
        centre, why = None, "no_section"
        for _ in range(cfg.preshape_draws if cfg.fit_to_target and len(pools[i]) >= 3 else 0):
            path = ClosingPath(robot, hand, cfg.closing_steps, closed_tips)
            centre, why = fit_grasp_to_section(pools[i], p, T[:3, :3], path, lateral_half, cfg, rng)
            if why not in ("not_opposed", "narrow"):
                break
            hand = rng.uniform(lo, hi)  # another pre-shape (fingers that squeeze against each other, wider)
            if why == "narrow":  # and another rotation about the approach: the section may be narrower there
                T[:3, :3] = _rotation_about(rolls, candidates, i, cfg, rng, memo)
        if why in ("narrow", "no_contact", "not_opposed"):
            rejected[why] += 1  # opening narrower than the observed section, or a finger that never reaches it
            continue
        T[:3, 3] = p + rng.uniform(*cfg.depth_range) * a if centre is None else centre
        res = solve_ik(
            robot,
            T,
            hand=hand,
            theta_init=warm.get(i),
            seed=int(rng.integers(1 << 31)),
            max_restarts=cfg.ik_restarts,
            max_iterations=cfg.ik_iterations,
            position_tolerance=cfg.position_tolerance / 5,
            rotation_tolerance=0.02,
            rotation_weight=1.0 if full_rotation else 0.3,
        )
        T_hand = robot.hand_pose(res.theta)
        ok = np.linalg.norm(T_hand[:3, 3] - T[:3, 3]) < cfg.position_tolerance and T_hand[:3, 0] @ a > cos_tol
        if full_rotation:
            ok = ok and res.rotation_error < np.radians(cfg.approach_tolerance_deg)
        if not ok:
            rejected["ik"] += 1
            continue
        tips = robot.fingertip_positions(res.theta)
        if index.support_z is not None and (
            tips[:, 2].min() < index.support_z - cfg.support_tolerance
            or T_hand[2, 3] < index.support_z + cfg.support_tolerance
        ):
            rejected["support"] += 1  # the fingers would go into the table
            continue
        gap, _ = index.tree.query(np.vstack([tips, T_hand[:3, 3]]))
        if gap.min() > meta.max_finger_gap:
            rejected["gap"] += 1
            continue
        if checker.check(res.theta, stop_at_first=True).in_collision or checker.check_self(res.theta).in_collision:
            rejected["collision"] += 1
            continue
        warm[i] = res.theta
        kept_theta.append(res.theta)
        kept_cand.append(i)
        kept_T.append(T_hand)
        kept_dirs.append(robot.closing_directions(res.theta))
        kept_tips.append(tips)
    J = len(meta.closing_directions)
    return Samples(
        np.array(kept_theta).reshape(-1, robot.dof),
        np.array(kept_cand, dtype=int),
        np.array(kept_T).reshape(-1, 4, 4),
        np.array(kept_dirs).reshape(-1, J, 3),
        np.array(kept_tips).reshape(-1, len(meta.fingertip_frames), 3),
        attempted=n_samples if K else 0,
        rejected=rejected,
    )
