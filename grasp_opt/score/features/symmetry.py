"""Family 2, symmetry / centre of mass: is the object balanced between the fingers?

``|N - N'| / (N + N')`` of the points on either side of the plane through c whose normal is the lateral
axis (perpendicular to the line joining the fingers), counted three ways: ``sym_near`` (all points within
the hand radius), ``sym_outside`` (only those not enclosed by the hand), ``sym_enclosed`` (only the enclosed
ones); and ``sym_depth``, the same along the approach axis. An empty count gives 1 (nothing balances) and
``sym_empty`` = 1.

Smooth twin: soft side tests sigma(l / tau) on the hand-frame coordinate l, weighted by the soft hand-radius
ball (and the soft enclosed box), and sqrt((N - N')^2 + eps^2) / (N + N' + eps) with eps = ``t * TAU_COUNT``
points: 1 when nothing is counted, -> the exact ratio as t -> 0; ``sym_empty`` = exp(-(N + N') / eps).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from grasp_opt.score.features.family import FeatureContext, FeatureFamily, SmoothContext, soft_step

__all__ = ["SymmetryFeatures"]


def _asym(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    tot = a + b
    empty = tot == 0
    return np.where(empty, 1.0, np.abs(a - b) / np.maximum(tot, 1)), empty


class SymmetryFeatures(FeatureFamily):
    name = "symmetry"

    def names(self, n_directions: int) -> list[str]:
        return ["sym_near", "sym_outside", "sym_enclosed", "sym_depth", "sym_empty"]

    def compute(self, ctx: FeatureContext) -> list[np.ndarray]:
        # the coarse tally's codes: (enclosed, side along lateral, side along approach), sides <0, =0, >0
        n = ctx.coarse.codes.reshape(-1, 2, 3, 3).astype(float)
        by_z = n.sum(axis=3)  # (M, enclosed, side_z)
        s_near, empty = _asym(by_z[:, :, 2].sum(1), by_z[:, :, 0].sum(1))
        s_out, _ = _asym(by_z[:, 0, 2], by_z[:, 0, 0])
        s_in, _ = _asym(by_z[:, 1, 2], by_z[:, 1, 0])
        by_x = n.sum(axis=(1, 2))
        s_dep, _ = _asym(by_x[:, 2], by_x[:, 0])
        return [s_near, s_out, s_in, s_dep, empty.astype(float)]

    def smooth(self, sctx: SmoothContext) -> list[ca.SX]:
        eps = sctx.tau_c
        lz, lx = sctx.local[2, :], sctx.local[0, :]
        pos, neg = soft_step(lz, sctx.tau_d), soft_step(-lz, sctx.tau_d)
        near, inside = sctx.in_radius, sctx.inside
        outside = near - inside

        def asym(w, a, b):
            na, nb = sctx.soft_count(w * a), sctx.soft_count(w * b)
            return ca.sqrt((na - nb) ** 2 + eps**2) / (na + nb + eps), na + nb

        s_near, tot = asym(near, pos, neg)
        s_out, _ = asym(outside, pos, neg)
        s_in, _ = asym(inside, pos, neg)
        s_dep, _ = asym(near, soft_step(lx, sctx.tau_d), soft_step(-lx, sctx.tau_d))
        return [s_near, s_out, s_in, s_dep, ca.exp(-tot / eps)]
