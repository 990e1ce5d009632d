"""``paper_refined``: the paper's sampling, then the best seeds refined by CasADi + IPOPT on the learned score
(DESIGN.md section 5; the problem is :mod:`grasp_opt.refine.problem`).

1. Sample and score exactly as ``paper`` does (:class:`~grasp_opt.methods.paper_sampling.PaperSampling` is
   called): by count (the plan context's budget) or, with ``time_budget_s``, in rounds of :data:`CHUNK` attempts
   for a share ``sampling_share`` of that wall-clock budget (pure sampling, ``refine=False``, spends all of it
   sampling). Where that share has kept fewer than ``min_seeds`` feasible samples (default 1), sampling goes
   on, up to the whole budget, until it has them: refinement needs a seed, and an arm whose feasible samples
   are rare (the Katana's: 4-5 in 0.35 s, median, on single-object Table 1 scenes) would otherwise plan less often than
   pure sampling at the same budget (65% of scenes against 71%, 2026-12-17, before this rule).
2. For each of the ``n_seeds`` best samples: its neighbourhood (fixed once per seed, padded), one IPOPT solve
   of max log sigma(beta . psi~(theta) + beta_0) + log P_I - w ||theta - theta_seed||^2 under the limits,
   clearance, support, finger-gap and on-target constraints, warm-started at the seed.
3. Every refined theta is re-checked exactly: joint limits, the hand centre within reach of the seed's, the
   sampler's support and gap tests, the planner's clearance checker (coal, the non-finger links with margin)
   and self-collision; then its exact features and image term give its score. It replaces its seed only if it
   is valid and scores higher. An IPOPT failure (infeasibility, restoration failure, an invalid number, an
   evaluation error) keeps the seed, and so does a solve stopped by IPOPT's wall-time safety net; a solve
   stopped by its iteration budget (:data:`BOUNDED_STATUSES`) is an ordinary early stop, and its end point goes
   to the re-check; where the end point fails it (a bounded solve can stop slightly infeasible), half and a
   quarter of its step are tried (:data:`STEP_FRACTIONS`), and the first that passes and scores higher is taken.

Solver status, iterations, time and what the re-check decided are data: ``scored.diagnostics["refinement"]``
(one entry per seed) and ``ctx.timings["refinement"]``.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from grasp_opt.methods.candidates import Candidates
from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from grasp_opt.methods.paper_sampling import PaperSampling
from grasp_opt.refine import Neighbourhood, NeighbourhoodSizes, RefineOptions, refinement_problem
from grasp_opt.score.features import compute_features

__all__ = ["RefinedSampling", "sample_for"]

BOUNDED_STATUSES = ("Maximum_Iterations_Exceeded",)  # a stop by the iteration budget; a clock's stop keeps the seed
STEP_FRACTIONS = (1.0, 0.5, 0.25)  # the solve's step, then shorter ones, until one passes the exact re-check
CHUNK = 12  # samples per sampling call under a time budget (one round over the default 12 candidates)


def _merge(parts: list[ScoredGrasps], name: str) -> ScoredGrasps:
    """One :class:`ScoredGrasps` from the rounds of a timed sampling (rows in round order)."""
    rows = [p for p in parts if len(p)] or parts[-1:]
    rejected: dict[str, int] = {}
    for p in parts:
        for k, v in p.rejected.items():
            rejected[k] = rejected.get(k, 0) + v
    first = rows[0]
    features = None if first.features is None else np.concatenate([p.features for p in rows])
    return ScoredGrasps(
        name, np.concatenate([p.theta for p in rows]), np.concatenate([p.transform_hand_to_world for p in rows]),
        np.concatenate([p.log_p_cloud for p in rows]), np.concatenate([p.log_p_image for p in rows]), features,
        first.feature_names, first.candidates, first.context, sum(p.n_samples for p in parts), rejected,
        max_plan_attempts=first.max_plan_attempts, reason=None if any(len(p) for p in parts) else parts[-1].reason,
    )  # fmt: skip


def sample_for(
    ctx: PlanContext,
    candidates: Candidates,
    seconds: float,
    name: str = "paper_timed",
    min_rows: int = 0,
    max_seconds: float | None = None,
) -> ScoredGrasps:
    """The paper's sampling and scoring (:class:`PaperSampling`) in rounds of :data:`CHUNK` attempts until
    ``seconds`` of wall clock are spent (at least one round), and beyond them, up to ``max_seconds``, until
    at least ``min_rows`` feasible samples were kept; stage times summed over the rounds."""
    t0 = time.perf_counter()
    limit = seconds if max_seconds is None else max(seconds, max_seconds)
    paper = PaperSampling()
    parts, spent, rows = [], {}, 0
    while True:
        ws_round = dataclasses.replace(ctx, budget=CHUNK, timings={})
        parts.append(paper.propose(ws_round, candidates))
        rows += len(parts[-1])
        for k, v in ws_round.timings.items():
            spent[k] = spent.get(k, 0.0) + v
        elapsed = time.perf_counter() - t0
        if parts[-1].n_samples == 0 or elapsed >= limit or (elapsed >= seconds and rows >= min_rows):
            break
    ctx.timings.update(spent)
    scored = _merge(parts, name)
    scored.context = ctx
    return scored


class RefinedSampling(GraspMethod):
    """Sampling + refinement (see the module docstring). ``time_budget_s`` None: the plan context's sample
    budget, then refinement of ``n_seeds`` (no time limit beyond IPOPT's per-solve bound)."""

    name = "paper_refined"
    summary = "the paper's sampling, the best seeds refined by IPOPT on the learned score (CasADi FK)"

    def __init__(
        self,
        n_seeds: int = 3,
        time_budget_s: float | None = None,
        refine: bool = True,
        sampling_share: float = 0.5,
        min_seeds: int = 1,
        sizes: NeighbourhoodSizes | None = None,
        options: RefineOptions | None = None,
    ):
        if n_seeds < 0:
            raise ValueError(f"n_seeds must be >= 0; got {n_seeds}")
        if time_budget_s is not None and time_budget_s <= 0:
            raise ValueError(f"time_budget_s must be positive seconds or None; got {time_budget_s}")
        if not 0.0 < sampling_share <= 1.0:
            raise ValueError(f"sampling_share must be in (0, 1]; got {sampling_share}")
        self.n_seeds = n_seeds
        self.time_budget_s = time_budget_s
        self.refine = refine
        if min_seeds < 0:
            raise ValueError(f"min_seeds must be >= 0; got {min_seeds}")
        self.sampling_share = sampling_share
        self.min_seeds = min_seeds
        self.sizes = sizes or NeighbourhoodSizes()
        self.options = options or RefineOptions()
        if not refine:
            self.name = "paper" if time_budget_s is None else "paper_timed"

    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        t_start = time.perf_counter()
        if self.time_budget_s is None:
            scored = PaperSampling().propose(ctx, candidates)  # the paper's samples and scores, then refinement
            scored.method = self.name
        else:
            share = self.sampling_share if self.refine else 1.0
            min_rows = self.min_seeds if self.refine else 0
            scored = sample_for(ctx, candidates, share * self.time_budget_s, self.name, min_rows, self.time_budget_s)
        if len(scored) == 0:
            return scored
        scored.theta = scored.theta.copy()
        scored.transform_hand_to_world = scored.transform_hand_to_world.copy()
        if self.refine and self.n_seeds > 0:
            deadline = None if self.time_budget_s is None else t_start + self.time_budget_s
            t = time.perf_counter()
            scored.diagnostics["refinement"] = self._refine(ctx, scored, deadline)
            ctx.timings["refinement"] = time.perf_counter() - t
        return scored

    # ------------------------------------------------------------------
    def _refine(self, ctx: PlanContext, scored: ScoredGrasps, deadline: float | None) -> list[dict]:
        robot = ctx.robot
        problem = refinement_problem(robot, self.sizes, self.options)
        m = ctx.model.grasp_score
        beta = m.weights / m.scale
        beta0 = float(m.bias - np.sum(m.weights * m.mean / m.scale))
        # the exact checker tests the links against the octree's voxels (with the margin): a point's voxel
        # reaches about half a voxel diagonal beyond it, a support point's voxel up to a voxel above it
        cfg = ctx.config
        clear_m = cfg.collision_margin + cfg.octree_resolution * np.sqrt(3.0) / 2.0
        plane_m = cfg.collision_margin + cfg.octree_resolution
        report = []
        for rank, i in enumerate(scored.order()[: self.n_seeds]):
            if deadline is not None and time.perf_counter() >= deadline:
                report.append({"rank": rank, "row": int(i), "status": "skipped: time budget spent"})
                continue
            theta0 = scored.theta[i]
            c0 = scored.transform_hand_to_world[i][:3, 3]
            nb = Neighbourhood.around(ctx.cloud.index, c0, ctx.hand.hand_radius,
                                      problem.sphere_centres_world(robot, theta0), self.sizes)  # fmt: skip
            params = problem.parameters(robot, theta0, c0, nb, beta, beta0)
            out = problem.solve(robot, theta0, params, clear_m, plane_m, nb.support_z is not None)
            entry = {"rank": rank, "row": int(i), "status": out.status, "success": out.success,
                     "iterations": out.iterations, "time_s": out.time_s, "objective_seed": out.objective_seed,
                     "objective": out.objective, "score_seed": float(scored.score[i]),
                     "truncated": [k for k, v in nb.truncated.items() if v],
                     "theta_shift_max": float(np.max(np.abs(out.theta - theta0))),
                     "centre_shift_m": float(np.linalg.norm(ctx.robot.hand_pose(out.theta)[:3, 3] - c0))}  # fmt: skip
            usable = out.success or out.status in BOUNDED_STATUSES
            reasons = [] if usable else ["solver failed: seed kept"]
            for alpha in STEP_FRACTIONS if usable else ():
                theta = theta0 + alpha * (out.theta - theta0)
                why = self._invalid(ctx, theta, c0)
                if why is None:
                    new = self._rescore(ctx, theta)
                    score = float(new["log_p_cloud"] + new["log_p_image"])
                    if score > entry["score_seed"] + 1e-9:
                        for k in ("theta", "transform_hand_to_world", "log_p_cloud", "log_p_image", "features"):
                            getattr(scored, k)[i] = new[k]
                        entry.update(score_refined=score, step_fraction=alpha)
                        why = "accepted"
                    else:
                        why = "no better than the seed"
                reasons.append(why)
                if why == "accepted":
                    break
            # the decision: accepted, or why the full step was not (the shorter steps' reasons follow it)
            entry["decision"] = "accepted" if reasons[-1] == "accepted" else reasons[0]
            entry["step_reasons"] = reasons
            report.append(entry)
        return report

    def _invalid(self, ctx: PlanContext, theta: np.ndarray, c_seed: np.ndarray) -> str | None:
        """Why ``theta`` fails the exact checks, or None when it passes them."""
        robot, meta, cfg = ctx.robot, ctx.robot.metadata, ctx.config.sampler
        if not np.all(np.isfinite(theta)) or not robot.limits.contains(theta, tol=1e-6):
            return "outside the joint limits"
        T = robot.hand_pose(theta)
        if np.linalg.norm(T[:3, 3] - c_seed) > self.sizes.reach_m + 1e-3:
            return "hand centre left the target"
        tips = robot.fingertip_positions(theta)
        sz = ctx.cloud.index.support_z
        if sz is not None and (tips[:, 2].min() < sz - cfg.support_tolerance or T[2, 3] < sz + cfg.support_tolerance):
            return "into the support"
        gap, _ = ctx.cloud.index.tree.query(np.vstack([tips, T[:3, 3]]))
        if gap.min() > meta.max_finger_gap:
            return "finger gap above the bound"
        if ctx.checker.check(theta, stop_at_first=True).in_collision or ctx.checker.check_self(theta).in_collision:
            return "in collision (exact check)"
        return None

    def _rescore(self, ctx: PlanContext, theta: np.ndarray) -> dict:
        robot = ctx.robot
        T = robot.hand_pose(theta)
        F = compute_features(ctx.cloud.index, T[None, :3, 3], T[None, :3, :3], robot.closing_directions(theta)[None],
                             ctx.hand, robot.fingertip_positions(theta)[None])[0]  # fmt: skip
        w_image = getattr(ctx.model, "image_weight", 1.0)  # the weight the paper method's score gives the image term
        return {"theta": theta, "transform_hand_to_world": T, "features": F,
                "log_p_cloud": float(ctx.model.grasp_score.log_prob(F[None])[0]),
                "log_p_image": float(w_image * ctx.image.log_prob(T[None, :3, 3])[0])}  # fmt: skip
