"""``paper``: Saxena, Wong & Ng (2008). Random sampling of likely configurations around the candidate hand
centres (:func:`grasp_opt.methods.sampler.sample_configurations`), each scored with the learned
log P(y=1 | theta, R) of its features plus the image term log P(y=1 | theta, I) at its hand centre; the
planner's argmax over the samples (those with a plan) is the grasp."""

from __future__ import annotations

import time

import numpy as np

from grasp_opt.methods.candidates import Candidates
from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from grasp_opt.methods.sampler import sample_configurations
from grasp_opt.score.features import compute_features
from kinematics import reach_check

__all__ = ["PaperSampling"]


def _no_sample_reason(samples, robot=None, candidates: Candidates | None = None) -> str:
    """Why no sample is feasible; when IK rejected every one that reached it, with the reach check of the
    candidate hand centre closest to the robot's base (:func:`kinematics.reach_check`: how far beyond it is)."""
    if samples.attempted == 0:
        return "no candidate hand centre: the target mask selects no 3-D point (dark, occluded or out of view)"
    r = samples.rejected
    text = (
        f"none of {samples.attempted} sampled configurations is feasible: {r.get('ik', 0)} unreachable (IK), "
        f"{r.get('support', 0)} into the support, {r.get('gap', 0)} too far from the object, "
        f"{r.get('collision', 0)} in collision"
    )
    known = ("ik", "support", "gap", "collision")
    other = {k: n for k, n in r.items() if k not in known and n}
    if other:  # rejections before the IK (the sampler's own checks)
        text += ", and before IK: " + ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in other.items())
    ik_only = r.get("ik", 0) > 0 and not (r.get("support", 0) or r.get("gap", 0) or r.get("collision", 0))
    if robot is not None and candidates is not None and len(candidates.points) and ik_only:
        base = robot.transform_base_to_world[:3, 3]
        nearest = candidates.points[np.argmin(np.linalg.norm(candidates.points - base, axis=1))]
        reach = reach_check(robot, nearest)
        if reach.reachable:  # the hand centre gets there in some orientation, the sampled ones did not
            text += (
                f"; the hand centre reaches the candidate nearest the base (at {_fmt(nearest)}, "
                f"{reach.distance_from_base_m:.2f} m from it), but in none of the sampled "
                "orientations"
            )
        else:  # the planner leads the reason with the placement problem (planner.placement_hint)
            text += f"; {reach.verdict}"
    return text


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


class PaperSampling(GraspMethod):
    name = "paper"
    summary = "the paper's method: random sampling of likely configurations, learned 3-D score x image term"

    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        t = time.perf_counter()
        samples = sample_configurations(
            ctx.robot,
            ctx.cloud.index,
            ctx.checker,
            candidates,
            ctx.budget,
            ctx.rng,
            ctx.config.sampler,
            target=ctx.cloud.target_points,
        )
        ctx.timings["sampling"] = time.perf_counter() - t
        names = ctx.model.grasp_score.feature_names
        T = samples.transform_hand_to_world
        if len(samples) == 0:
            empty = np.zeros(0)
            return ScoredGrasps(
                self.name,
                samples.theta,
                T,
                empty,
                empty,
                np.zeros((0, len(names))),
                names,
                candidates,
                ctx,
                samples.attempted,
                dict(samples.rejected),
                reason=_no_sample_reason(samples, ctx.robot, candidates),
                cause="no_target" if samples.attempted == 0 else None,
            )
        t = time.perf_counter()
        F = compute_features(
            ctx.cloud.index, T[:, :3, 3], T[:, :3, :3], samples.directions, ctx.hand, samples.fingertips
        )
        ctx.timings["features"] = time.perf_counter() - t
        t = time.perf_counter()
        lp_cloud = ctx.model.grasp_score.log_prob(F)
        lp_image = ctx.model.image_weight * ctx.image.log_prob(T[:, :3, 3])  # w log P(y=1 | I), w from validation
        ctx.timings["score"] = time.perf_counter() - t
        return ScoredGrasps(
            self.name,
            samples.theta,
            T,
            lp_cloud,
            lp_image,
            F,
            names,
            candidates,
            ctx,
            samples.attempted,
            dict(samples.rejected),
            max_plan_attempts=ctx.config.max_plan_attempts,
        )
