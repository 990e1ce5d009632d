"""Family 1, presence / contact: how much of the object is near the hand centre and inside the hand.

``sphere_r{1,2,3,8}cm``: points within spheres around the centre c (1, 2, 3 cm on the fine cloud, 8 cm on
the coarse one); ``enclosed``: points inside the box of the hand frame spanned by the palm and the open
fingers; all counts enter as ``log(1 + count)``. ``nearest_m``: distance from c to the nearest point, capped
at the hand radius.

Smooth twin (:meth:`PresenceFeatures.smooth`): each count a sum of sigmoids of the signed distance to the
sphere (or of the six box faces and the hand-radius ball for ``enclosed``), then ``log1p``; ``nearest_m`` a
soft-min over the fine neighbourhood and the hand radius.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from grasp_opt.score.features.family import (
    PCA_RADII_M,
    SPHERE_RADII_M,
    FeatureContext,
    FeatureFamily,
    SmoothContext,
    soft_min,
    soft_step,
)

__all__ = ["SPHERE_RADII_M", "PresenceFeatures"]


class PresenceFeatures(FeatureFamily):
    name = "presence"

    def names(self, n_directions: int) -> list[str]:
        return [f"sphere_r{int(r * 100)}cm" for r in SPHERE_RADII_M] + ["enclosed", "nearest_m"]

    def compute(self, ctx: FeatureContext) -> list[np.ndarray]:
        counts = np.hstack([ctx.fine.within, ctx.coarse.within])  # SPHERE_RADII_M, fine then coarse
        enclosed = ctx.coarse.codes[:, 9:].sum(axis=1)  # codes 9.. are the enclosed points
        R = ctx.hand.hand_radius
        nearest, _ = ctx.cloud.tree.query(ctx.centres, distance_upper_bound=R)
        cols = [np.log1p(counts[:, k].astype(float)) for k in range(counts.shape[1])]
        return cols + [np.log1p(enclosed.astype(float)), np.minimum(nearest, R)]

    def smooth(self, sctx: SmoothContext) -> list[ca.SX]:
        cols = []
        for r in SPHERE_RADII_M:
            if r <= PCA_RADII_M[0] + 1e-12:
                w = sctx.fine_mask * soft_step(r - sctx.fine_dist, sctx.tau_d)
            else:
                w = sctx.in_radius * soft_step(r - sctx.coarse_dist, sctx.tau_d)
            cols.append(ca.log1p(sctx.soft_count(w)))
        R = sctx.hand.hand_radius
        d = sctx.fine_dist + (1.0 - sctx.fine_mask) * 10.0  # padding is 10 m away
        nearest = soft_min(ca.horzcat(d, R), sctx.tau_d)
        return cols + [ca.log1p(sctx.soft_count(sctx.inside)), nearest]
