"""``image_only``: the paper's 2-D baseline (Saxena et al. 2006). The hand centre at the best image points
(3 candidates), approaching along the camera ray through each, the rotation about the approach one of eight
(45 degrees apart), fingers at the middle of their pre-shape ranges; no 3-D features. Configurations are
ordered by the image term, then by roll; every one that IK places within 5 mm of its centre, clear of the
cloud, is proposed, and the planner takes the first with a plan."""

from __future__ import annotations

import time

import numpy as np

from grasp_opt.hand_frame import hand_rotation
from grasp_opt.methods.candidates import Candidates
from grasp_opt.methods.family import GraspMethod, PlanContext, ScoredGrasps
from kinematics import solve_ik

__all__ = ["ImageOnly"]

N_ROLLS = 8
POSITION_TOLERANCE_M = 0.005


class ImageOnly(GraspMethod):
    name = "image_only"
    summary = "the 2-D baseline: hand centre at the best image point, approach along the camera ray"

    def n_candidates(self, config) -> int:
        return 3

    def propose(self, ctx: PlanContext, candidates: Candidates) -> ScoredGrasps:
        t = time.perf_counter()
        r = ctx.robot
        meta = r.metadata
        hand = np.mean(meta.preshape_bounds(), axis=0)  # the middle of each dof's pre-shape range
        camera = ctx.cloud.camera_position
        tries = 0
        thetas, poses, lps, seeds = [], [], [], []
        rejected = {"ik": 0, "collision": 0}
        for i in np.argsort(-candidates.log_p_image, kind="stable"):
            p = candidates.points[i]
            a = p - camera
            a /= np.linalg.norm(a)
            for roll in np.arange(N_ROLLS) * (2 * np.pi / N_ROLLS):
                tries += 1
                T = np.eye(4)
                T[:3, :3] = hand_rotation(a, roll)
                T[:3, 3] = p
                weight = 1.0 if r.metadata.orients_freely else 0.3
                ik = solve_ik(
                    r,
                    T,
                    hand=hand,
                    seed=tries,
                    max_restarts=2,
                    position_tolerance=1e-3,
                    rotation_tolerance=2e-2,
                    rotation_weight=weight,
                )
                T_hand = r.hand_pose(ik.theta)
                if np.linalg.norm(T_hand[:3, 3] - p) > POSITION_TOLERANCE_M:
                    rejected["ik"] += 1
                    continue
                if ctx.checker.check(ik.theta, stop_at_first=True).in_collision:
                    rejected["collision"] += 1
                    continue
                thetas.append(ik.theta)
                poses.append(T_hand)
                lps.append(candidates.log_p_image[i])  # where the image term was evaluated (within 5 mm)
                seeds.append(tries)
        ctx.timings["sampling"] = time.perf_counter() - t
        n = len(thetas)
        return ScoredGrasps(
            self.name,
            np.array(thetas).reshape(n, r.dof),
            np.array(poses).reshape(n, 4, 4),
            np.zeros(n),
            np.array(lps, dtype=float),
            None,
            [],
            candidates,
            ctx,
            tries,
            rejected,
            path_seeds=np.array(seeds, dtype=int),
            max_plan_attempts=None,
            reason=None if n else "no image candidate can be reached clear of the cloud",
        )
