"""Family 3, local planarity / force closure: do the fingers close along the surface's thin direction?

Principal directions u_1, u_2, u_3 (variances l1 >= l2 >= l3) of the points within ``radius`` of c; for each
finger direction f_j: ``pca{R}_s{i}_f{j}`` = |u_i . f_j| and ``pca{R}_d{i}_f{j}`` = ((l1 - li) / (l1 - l3) -
s_ij)^2, plus the shape ratios ``pca{R}_l2_l1``, ``pca{R}_l3_l1`` (R: the radius in cm). Fewer than 3 points
or l1 - l3 < 1e-12 (degenerate): s = d = 0, ratios 0 and ``pca{R}_degenerate`` = 1. The 3 cm scale counts the
fine cloud, the 6 cm one the coarse cloud.

Smooth twin (:meth:`PlanarityFeatures.smooth`): the covariance of the neighbourhood with soft weights
sigma((R - d) / tau); its eigenvalues in closed form (the trigonometric solution of the 3x3 symmetric
eigenproblem, ordered l1 >= l2 >= l3 by construction); and instead of eigenvectors, whose sign and choice are
not smooth, the eigenprojectors P_i = prod_{k != i} (C - l_k I) / (l_i - l_k), so that
s_ij = sqrt(f_j^T P_i f_j) = |u_i . f_j| without choosing a sign. Denominators get eps = 1e-10 m^2 (far
below the variances of a 1 cm voxel cloud); equal eigenvalues (where the exact u_i are arbitrary too) stay
finite. The degenerate indicator is sigma((2.5 - n) / tau_count); it blends the other columns to 0.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from grasp_opt.score.features.family import PCA_RADII_M, FeatureContext, FeatureFamily, SmoothContext, soft_step

EPS_EIG_M2 = 1e-10  # [m^2] regularises eigenvalue gaps in the smooth twin

__all__ = ["PlanarityFeatures"]


class PlanarityFeatures(FeatureFamily):
    name = "planarity"

    def __init__(self, radius_m: float):
        if radius_m not in PCA_RADII_M:
            raise ValueError(f"planarity radius must be one of {PCA_RADII_M} m (the tallies' radii); got {radius_m}")
        self.radius_m = radius_m
        self.tag = f"pca{int(round(radius_m * 100))}"

    def names(self, n_directions: int) -> list[str]:
        names = []
        for j in range(1, n_directions + 1):
            names += [f"{self.tag}_s{i}_f{j}" for i in (1, 2, 3)] + [f"{self.tag}_d{i}_f{j}" for i in (1, 2, 3)]
        return names + [f"{self.tag}_l2_l1", f"{self.tag}_l3_l1", f"{self.tag}_degenerate"]

    def compute(self, ctx: FeatureContext) -> list[np.ndarray]:
        moments = ctx.fine.moments if self.radius_m == PCA_RADII_M[0] else ctx.coarse.moments
        return _planarity(moments, ctx.directions)

    def smooth(self, sctx: SmoothContext) -> list[ca.SX]:
        if self.radius_m == PCA_RADII_M[0]:
            X, w = sctx.fine_offsets, sctx.fine_mask * soft_step(self.radius_m - sctx.fine_dist, sctx.tau_d)
        else:
            X, w = sctx.coarse_offsets, sctx.in_radius * soft_step(self.radius_m - sctx.coarse_dist, sctx.tau_d)
        return _smooth_planarity(X, w, sctx.directions, sctx.tau_c)


def _planarity(moments: np.ndarray, directions: np.ndarray) -> list[np.ndarray]:
    """The planarity features of one scale from the tallies' ``moments`` ``(M, 10)`` (count, sums of the
    offsets, sums of their products xx, xy, xz, yy, yz, zz)."""
    M = len(moments)
    n = moments[:, 0]
    s1 = moments[:, 1:4]
    s2 = np.empty((M, 3, 3))
    for col, (a, b) in enumerate(((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))):
        s2[:, a, b] = s2[:, b, a] = moments[:, 4 + col]
    nn = np.maximum(n, 1)
    mean = s1 / nn[:, None]
    cov = s2 / nn[:, None, None] - mean[:, :, None] * mean[:, None, :]
    lam, U = np.linalg.eigh(cov)  # ascending
    lam, U = lam[:, ::-1], U[:, :, ::-1]  # l1 >= l2 >= l3, columns u1, u2, u3
    span = lam[:, 0] - lam[:, 2]
    degenerate = (n < 3) | (span < 1e-12)
    safe_span = np.where(degenerate, 1.0, span)
    ideal = (lam[:, :1] - lam) / safe_span[:, None]
    cols = []
    for j in range(directions.shape[1]):
        s = np.abs(np.einsum("mki,mk->mi", U, directions[:, j]))  # (M, 3): |u_i . f_j|
        dd = (ideal - s) ** 2
        s = np.where(degenerate[:, None], 0.0, s)
        dd = np.where(degenerate[:, None], 0.0, dd)
        cols += [s[:, 0], s[:, 1], s[:, 2], dd[:, 0], dd[:, 1], dd[:, 2]]
    l1 = np.where(degenerate, 1.0, lam[:, 0])
    return cols + [
        np.where(degenerate, 0.0, lam[:, 1] / l1),
        np.where(degenerate, 0.0, lam[:, 2] / l1),
        degenerate.astype(float),
    ]


def _det3(A):
    """The determinant of a 3x3 symbolic matrix by cofactors (SX or MX alike)."""
    return (
        A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1])
        - A[0, 1] * (A[1, 0] * A[2, 2] - A[1, 2] * A[2, 0])
        + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0])
    )


def _smooth_planarity(X: ca.SX, w: ca.SX, directions: ca.SX, tau_count) -> list[ca.SX]:
    """The smooth planarity columns from offsets ``X`` (3, N) with soft weights ``w`` (1, N)."""
    n = ca.sum2(w)
    nn = ca.fmax(n, 1.0)
    mean = ca.mtimes(X, w.T) / nn
    Xw = X * ca.repmat(w, 3, 1)
    C = ca.mtimes(Xw, X.T) / nn - ca.mtimes(mean, mean.T)
    C = 0.5 * (C + C.T)
    eye = ca.DM.eye(3)
    q = ca.trace(C) / 3.0
    B = C - q * eye
    p = ca.sqrt(ca.trace(ca.mtimes(B, B)) / 6.0 + 1e-24)
    r = _det3(B / p) / 2.0
    r = ca.fmin(ca.fmax(r, -1.0 + 1e-12), 1.0 - 1e-12)
    phi = ca.acos(r) / 3.0
    l1 = q + 2.0 * p * ca.cos(phi)
    l3 = q + 2.0 * p * ca.cos(phi + 2.0 * np.pi / 3.0)
    l2 = 3.0 * q - l1 - l3
    lam = [l1, l2, l3]
    eps = EPS_EIG_M2
    projectors = []
    for i in range(3):
        P = eye
        for k in range(3):
            if k != i:
                gap = lam[i] - lam[k]
                P = ca.mtimes(P, (C - lam[k] * eye)) / (gap + ca.sign(gap) * eps + (gap == 0) * eps)
        projectors.append(P)
    span = l1 - l3 + eps
    ideal = [(l1 - li) / span for li in lam]
    degenerate = soft_step(2.5 - n, tau_count)
    keep = 1.0 - degenerate
    cols = []
    for j in range(directions.shape[1]):
        f = directions[:, j]
        s = [ca.sqrt(ca.fmax(ca.mtimes(f.T, ca.mtimes(P, f)), 0.0) + 1e-12) for P in projectors]
        cols += [keep * si for si in s] + [keep * (ideal[i] - s[i]) ** 2 for i in range(3)]
    return cols + [keep * l2 / (l1 + eps), keep * l3 / (l1 + eps), degenerate]
