"""Heights above the support surface (not in the paper: its features never see the table).

``centre_height_m``: the hand centre's height above the support plane (or the lowest object point when no
plane was found); ``tip_clearance_m``: the lowest fingertip's height (the centre's without fingertips).
Both clipped to +-``HEIGHT_CAP_M``. Smooth twin: the same (the clip is exact, never active near a grasp), the
lowest fingertip a soft-min.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from grasp_opt.score.features.family import FeatureContext, FeatureFamily, SmoothContext, soft_min

__all__ = ["HEIGHT_CAP_M", "HeightFeatures"]

HEIGHT_CAP_M = 0.3


class HeightFeatures(FeatureFamily):
    name = "height"

    def names(self, n_directions: int) -> list[str]:
        return ["centre_height_m", "tip_clearance_m"]

    def compute(self, ctx: FeatureContext) -> list[np.ndarray]:
        cloud = ctx.cloud
        base = cloud.support_z if cloud.support_z is not None else float(cloud.points[:, 2].min())
        height = np.clip(ctx.centres[:, 2] - base, -HEIGHT_CAP_M, HEIGHT_CAP_M)
        if ctx.fingertips is None:
            return [height, height]
        clearance = np.clip(ctx.fingertips[:, :, 2].min(axis=1) - base, -HEIGHT_CAP_M, HEIGHT_CAP_M)
        return [height, clearance]

    def smooth(self, sctx: SmoothContext) -> list[ca.SX]:
        def clip(x):
            return ca.fmin(ca.fmax(x, -HEIGHT_CAP_M), HEIGHT_CAP_M)

        height = clip(sctx.centre[2] - sctx.base_z)
        if sctx.fingertips.shape[1] == 0:
            return [height, height]
        return [height, clip(soft_min(sctx.fingertips[2, :], sctx.tau_d) - sctx.base_z)]
