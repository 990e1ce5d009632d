"""Refinement as a step any method can end with: :func:`refine` takes any method's :class:`ScoredGrasps` and
returns them with their best rows refined (docs/math.md; the NLP is :mod:`grasp_opt.refine.problem`).

1. The contact surface: the workspace's target points completed by their mirror image
   (:class:`~grasp_opt.refine.contact.ContactSurface`), made once per call.
2. For each of the ``n_seeds`` best rows (:meth:`ScoredGrasps.order`: the score, or a method's own priority) that
   the method lets refinement move (``ScoredGrasps.refinable``; the others stay as they are, without a solve):
   one IPOPT solve, warm-started at the row, of the learned log-probability of the smooth features under the
   contact, opposition, clearance, support, reach and joint-limit constraints, within ``max_iter`` iterations.
3. Every end point of a converged solve, or of one stopped by its iteration budget, is re-checked exactly: joint
   limits, the hand centre within reach of the seed's and backed off along the seed's approach axis by no more than
   the row's ``ScoredGrasps.max_backoff_m`` (where the method sets one), the sampler's support and gap tests, the
   planner's clearance checker (coal, the non-finger links with margin) and self-collision, and the method's own test
   of a moved row where it gives one (``ScoredGrasps.moved_row_check``); then its exact features
   and image term give its score. It replaces its row only if it is valid and scores higher; where the full step
   fails, half and a quarter of it are tried (:data:`STEP_FRACTIONS`). A failed solve (infeasible, restoration
   failed, an invalid number, an evaluation error) keeps the row.

With ``RefineConfig.step = "random"`` (the control of a comparison, method ``geometric_random_step``), a row whose
solve step 3 accepts is moved instead by a step of the same length (the Euclidean norm in theta) in a uniformly
random direction: the first of ``random_draws`` draws whose end passes the same exact re-check, rescored, its
score not compared with the seed's. The control moves the same rows as far as refinement does, so a gain over it
is the optimisation's direction, not the movement. Its random generator is seeded by ``RefineConfig.random_seed``,
the rank and the seed row's theta.

Everything is a count (seeds, iterations, steps), so the same input refines the same way under any load. Each
solve is a :class:`SolveReport` in ``diagnostics["refinement"]`` (as a dict); the call's wall time (measured,
never used to decide) is ``workspace.timings["refinement"]``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from dataclasses import dataclass, field

import numpy as np

from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.family import PlanContext, ScoredGrasps
from grasp_opt.refine.contact import ContactSurface
from grasp_opt.refine.neighbourhood import NeighbourhoodSizes
from grasp_opt.refine.problem import RefineOptions, refinement_problem
from grasp_opt.score.features import compute_features

__all__ = ["STEP_FRACTIONS", "STEPS", "RefineConfig", "SolveReport", "refine"]

BOUNDED_STATUSES = ("Maximum_Iterations_Exceeded",)  # a stop by the iteration budget: its end point is re-checked
STEP_FRACTIONS = (1.0, 0.5, 0.25)  # the solve's step, then shorter ones, until one passes the exact re-check
STEPS = ("optimised", "random")  # the solve's own step, or the control's random one of the same length


@dataclass(frozen=True)
class RefineConfig:
    """What :func:`refine` does: how many of the best rows it refines (``n_seeds``), the neighbourhood sizes of a
    solve, the solver's options (:class:`RefineOptions`: iteration budget, tolerances), and which step is
    applied (``step``: ``"optimised"``, the solve's; ``"random"``, the control's: where the solve's step is accepted,
    a step of its length in a random direction instead, the first of ``random_draws`` drawn with ``random_seed``
    that passes the exact re-check)."""

    n_seeds: int = 3
    sizes: NeighbourhoodSizes = field(default_factory=NeighbourhoodSizes)
    options: RefineOptions = field(default_factory=RefineOptions)
    step: str = "optimised"
    random_seed: int = 0
    random_draws: int = 20

    def validate(self) -> RefineConfig:
        if self.n_seeds < 0:
            raise ValueError(f"RefineConfig.n_seeds must be >= 0; got {self.n_seeds}")
        if self.step not in STEPS:
            raise ValueError(f"RefineConfig.step must be one of {STEPS}; got {self.step!r}")
        if self.random_draws < 1:
            raise ValueError(f"RefineConfig.random_draws must be >= 1; got {self.random_draws}")
        self.sizes.validate()
        self.options.validate()
        return self


@dataclass
class SolveReport:
    """One solve, as data: which row (``rank`` among the refined, ``row`` in the result), IPOPT's status,
    whether it converged and in how many iterations, its wall time (s, measured only), the smooth objective
    at the seed and at the end, the largest violation of the hard constraints at the end (cm; cm^2 for the
    reach), each finger's signed contact distance at closure (m) and opposition margin (cosine beyond the
    cone's; >= 0 met; None for a finger with no opposite side) at the seed and at the end, the closure
    fractions at the end, the score of the seed and of the refined row
    (None where none was accepted), how far the solve moved theta and the hand centre, the re-check's verdict
    (``decision``: ``"accepted"`` or why the full step was not; ``step_reasons``: each step tried), and which
    step was applied (``step``, :data:`STEPS`; ``step_norm``, the Euclidean length in theta of the step taken, 0
    where the seed was kept)."""

    rank: int
    row: int
    status: str
    converged: bool
    iterations: int
    time_s: float
    objective_seed: float
    objective: float
    constraint_violation: float
    contact_seed_m: list[float]
    contact_m: list[float]
    opposition_seed: list[float | None]
    opposition: list[float | None]
    closure: list[float]
    score_seed: float
    decision: str
    step_reasons: list[str]
    theta_shift_max: float
    centre_shift_m: float
    contact_points: int
    truncated: list[str]
    score_refined: float | None = None
    step_fraction: float | None = None
    step: str = "optimised"
    step_norm: float = 0.0

    @property
    def success(self) -> bool:
        return self.converged

    def as_dict(self) -> dict:
        out = dataclasses.asdict(self)
        out["success"] = self.converged
        return out


def _floats(v) -> list:
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(v, dtype=float).ravel()]


def refine(scored: ScoredGrasps, config: RefineConfig | None = None) -> ScoredGrasps:
    """``scored`` with its ``config.n_seeds`` best rows refined (see the module docstring); the rows are copied,
    the input is not changed. The result keeps the method's name, priority and other fields."""
    config = (config or RefineConfig()).validate()
    out = dataclasses.replace(scored, diagnostics=dict(scored.diagnostics))
    if len(scored) == 0 or config.n_seeds == 0:
        return out
    for k in ("theta", "transform_hand_to_world", "log_p_cloud", "log_p_image"):
        setattr(out, k, getattr(scored, k).copy())
    if scored.features is not None:
        out.features = scored.features.copy()
    ctx = scored.context
    t = time.perf_counter()
    out.diagnostics["refinement"] = [r.as_dict() for r in _refine_rows(ctx, out, config)]
    ctx.timings["refinement"] = ctx.timings.get("refinement", 0.0) + time.perf_counter() - t
    return out


def _refine_rows(ctx: PlanContext, scored: ScoredGrasps, config: RefineConfig) -> list[SolveReport]:
    robot = ctx.robot
    problem = refinement_problem(robot, config.sizes, config.options)
    surface = ContactSurface.from_target(ctx.cloud.target_points, ctx.cloud.camera_position, ctx.cloud.support_z)
    if surface is None:  # too few target points: the cloud's points near the rows stand in for the target
        surface = ContactSurface.from_target(ctx.cloud.index.points, ctx.cloud.camera_position, None, mirror=False)
    m = ctx.model.grasp_score
    beta = m.weights / m.scale
    beta0 = float(m.bias - np.sum(m.weights * m.mean / m.scale))
    # the exact checker tests the links against the octree's voxels (with the margin): a point's voxel
    # reaches about half a voxel diagonal beyond it, a support point's voxel up to a voxel above it
    cfg = ctx.config
    clear_m = cfg.collision_margin + cfg.octree_resolution * np.sqrt(3.0) / 2.0
    plane_m = cfg.collision_margin + cfg.octree_resolution
    reports = []
    bounds = _per_row(scored, "max_backoff_m", np.inf, float)
    refinable = _per_row(scored, "refinable", True, bool)
    for rank, i in enumerate(scored.order()[: config.n_seeds]):
        if not refinable[i]:  # the method keeps this row as it placed it
            continue
        theta0 = scored.theta[i].copy()
        c0 = scored.transform_hand_to_world[i][:3, 3].copy()
        back = _Backoff(scored.transform_hand_to_world[i][:3, 0].copy(), float(bounds[i]))
        score0 = float(scored.score[i])
        if ctx.score_index is not None:  # the seed scored on the score's own view, as every step is
            seed_scores = _rescore(ctx, theta0)
            score0 = float(seed_scores["log_p_cloud"] + seed_scores["log_p_image"])
        setup = problem.prepare(robot, theta0, _score_index(ctx), surface, beta, beta0)
        out = problem.solve(robot, setup, clear_m, plane_m, setup.neighbourhood.support_z is not None)
        usable = out.converged or out.status in BOUNDED_STATUSES
        step = out.theta - theta0
        reasons = [] if usable else ["solver failed: seed kept"]
        accepted, new, applied = None, None, np.zeros_like(theta0)
        for alpha in STEP_FRACTIONS if usable else ():
            theta = theta0 + alpha * step
            why = _invalid(ctx, theta, c0, config.sizes.reach_m, back, _row_check(scored, i))
            if why is None:
                new = _rescore(ctx, theta)
                score = float(new["log_p_cloud"] + new["log_p_image"])
                if score > score0 + 1e-9:
                    accepted, applied = (score, alpha), alpha * step
                    why = "accepted"
                else:
                    why = "no better than the seed"
            reasons.append(why)
            if why == "accepted":
                break
        if accepted is not None and config.step == "random":
            new, applied = _random_move(ctx, theta0, c0, applied, config, rank, back, _row_check(scored, i))
            if new is None:
                accepted = None
                reasons = [f"no random step passed the re-check in {config.random_draws} draws", *reasons]
            else:
                accepted = (float(new["log_p_cloud"] + new["log_p_image"]), accepted[1])
        if accepted is not None:
            for k in ("theta", "transform_hand_to_world", "log_p_cloud", "log_p_image", "features"):
                if getattr(scored, k) is not None:
                    getattr(scored, k)[i] = new[k]
        reports.append(
            SolveReport(
                rank,
                int(i),
                out.status,
                out.converged,
                out.iterations,
                out.time_s,
                out.objective_seed,
                out.objective,
                out.constraint_violation,
                _floats(out.contact_seed_m),
                _floats(out.contact_m),
                _floats(out.opposition_seed),
                _floats(out.opposition),
                _floats(out.closure),
                score0,
                "accepted" if accepted else reasons[0],
                reasons,
                float(np.max(np.abs(out.theta - theta0))),
                float(np.linalg.norm(robot.hand_pose(out.theta)[:3, 3] - c0)),
                setup.contact_points,
                [k for k, v in setup.neighbourhood.truncated.items() if v],
                None if accepted is None else accepted[0],
                None if accepted is None else accepted[1],
                config.step,
                float(np.linalg.norm(applied)),
            )
        )
    return reports


def _random_move(
    ctx: PlanContext,
    theta0: np.ndarray,
    c0: np.ndarray,
    applied: np.ndarray,
    config: RefineConfig,
    rank: int,
    back: _Backoff | None = None,
    row_check=None,
) -> tuple[dict | None, np.ndarray]:
    """The control's move: the first of ``config.random_draws`` steps of ``applied``'s Euclidean length, each in a
    uniformly random direction, whose end passes the exact re-check, rescored (its score is not compared with
    the seed's); ``(None, zeros)`` when none passes. The generator is seeded by ``config.random_seed``, ``rank`` and
    ``theta0``'s bytes, so the same input draws the same steps."""
    norm = float(np.linalg.norm(applied))
    key = int.from_bytes(hashlib.sha256(np.ascontiguousarray(theta0, dtype=float).tobytes()).digest()[:8], "little")
    rng = np.random.default_rng([int(config.random_seed), int(rank), key])
    moving = np.ones(theta0.shape)
    if config.options.hand == "fixed":  # the same dofs as the solve moves: the arm's
        moving[ctx.robot.n_arm :] = 0.0
    for _ in range(config.random_draws):
        direction = rng.standard_normal(theta0.shape) * moving
        step = direction / np.linalg.norm(direction) * norm
        if _invalid(ctx, theta0 + step, c0, config.sizes.reach_m, back, row_check) is None:
            return _rescore(ctx, theta0 + step), step
    return None, np.zeros_like(theta0)


def _per_row(scored: ScoredGrasps, name: str, default, dtype) -> np.ndarray:
    """``scored``'s per-row field ``name`` as an ``(S,)`` array (``default`` everywhere where it is None)."""
    value = getattr(scored, name)
    if value is None:
        return np.full(len(scored), default, dtype=dtype)
    out = np.asarray(value, dtype=dtype)
    if out.shape != (len(scored),) or (dtype is float and np.isnan(out).any()):
        raise PlannerInputError(
            f"ScoredGrasps.{name} must hold one value per row ({len(scored)} rows, no NaN); got shape {out.shape}: "
            f"give one entry per row of theta, or None"
        )
    return out


@dataclass(frozen=True)
class _Backoff:
    """A row's bound on refinement's back-off: the seed's approach axis (world, unit) and how far (m) the hand centre
    may move against it (inf: free)."""

    approach: np.ndarray
    bound_m: float

    def exceeded(self, c_seed: np.ndarray, c: np.ndarray) -> bool:
        return bool(-(c - c_seed) @ self.approach > self.bound_m + 1e-6)


def _row_check(scored: ScoredGrasps, i: int):
    """Row ``i``'s own test of a moved configuration, ``theta -> str | None`` (None: the method has none)."""
    check = scored.moved_row_check
    return None if check is None else (lambda theta: check(i, theta))


def _invalid(
    ctx: PlanContext,
    theta: np.ndarray,
    c_seed: np.ndarray,
    reach_m: float,
    back: _Backoff | None = None,
    row_check=None,
) -> str | None:
    """Why ``theta`` fails the exact checks (and then the row's own test, ``row_check``), or None when it passes
    them."""
    robot, meta, cfg = ctx.robot, ctx.robot.metadata, ctx.config.sampler
    if not np.all(np.isfinite(theta)) or not robot.limits.contains(theta, tol=1e-6):
        return "outside the joint limits"
    T = robot.hand_pose(theta)
    if np.linalg.norm(T[:3, 3] - c_seed) > reach_m + 1e-3:
        return "hand centre left the target"
    if back is not None and back.exceeded(c_seed, T[:3, 3]):
        return "hand backed off its approach beyond the row's bound"
    tips = robot.fingertip_positions(theta)
    sz = ctx.cloud.index.support_z
    if sz is not None and (tips[:, 2].min() < sz - cfg.support_tolerance or T[2, 3] < sz + cfg.support_tolerance):
        return "into the support"
    gap, _ = ctx.cloud.index.tree.query(np.vstack([tips, T[:3, 3]]))
    if gap.min() > meta.max_finger_gap:
        return "finger gap above the bound"
    if ctx.checker.check(theta, stop_at_first=True).in_collision or ctx.checker.check_self(theta).in_collision:
        return "in collision (exact check)"
    return None if row_check is None else row_check(theta)


def _score_index(ctx: PlanContext):
    """The feature index the learned score reads here: the method's ``score_index`` where it set one."""
    return ctx.cloud.index if ctx.score_index is None else ctx.score_index


def _rescore(ctx: PlanContext, theta: np.ndarray) -> dict:
    robot = ctx.robot
    T = robot.hand_pose(theta)
    F = compute_features(
        _score_index(ctx),
        T[None, :3, 3],
        T[None, :3, :3],
        robot.closing_directions(theta)[None],
        ctx.hand,
        robot.fingertip_positions(theta)[None],
    )[0]
    w_image = getattr(ctx.model, "image_weight", 1.0)  # the weight the paper method's score gives the image term
    return {
        "theta": theta,
        "transform_hand_to_world": T,
        "features": F,
        "log_p_cloud": float(ctx.model.grasp_score.log_prob(F[None])[0]),
        "log_p_image": float(w_image * ctx.image.log_prob(T[None, :3, 3])[0]),
    }
