"""The paper's features psi(R, theta) of a point cloud around hand configurations (DESIGN.md section 4).

A configuration enters through its hand frame (centre c, rotation whose columns are approach a, closing b,
lateral l) and its finger closing directions f_j (one for a parallel gripper, two for the three-finger
hand), all in the world frame; :class:`HandGeometry` holds the hand's sizes from its metadata.

Cloud preparation (:class:`CloudIndex`): the support plane (when found, see
:func:`grasp_opt.cloud.support_height`) is removed first, so that the counts see the objects, not the
table; then the cloud is reduced to one point per 1 cm voxel (the fine cloud)
and to one per 2 cm voxel (the coarse cloud), so counts measure surface area rather than sensor density (a
SwissRanger at 1 m samples every ~5 mm; any denser sensor is reduced to the same density), and the number
of neighbour pairs stays small enough for 1,000 configurations in tens of milliseconds. Small spheres and
the 3 cm planarity use the fine cloud; the hand-sized neighbourhoods (8 cm sphere, enclosed volume,
symmetry, 6 cm planarity) the coarse one. Every count enters as ``log(1 + count)``.

Families, each feature named (``feature_names``), version :data:`FEATURE_VERSION`:

1. Presence / contact: ``sphere_r{1,2,3,8}cm`` points within spheres around c (1, 2, 3 cm on the fine
   cloud, 8 cm on the coarse one); ``enclosed`` points inside
   the box of the hand frame spanned by palm and open fingers; ``nearest_m`` distance from c to the
   nearest point (capped at the hand radius).
2. Symmetry / centre of mass: ``|N - N'| / (N + N')`` of the points on either side of the plane through c
   whose normal is the lateral axis (the axis perpendicular to the line joining the fingers), counted three
   ways: ``sym_near`` (all points within the hand radius), ``sym_outside`` (only those not enclosed by the
   hand), ``sym_enclosed`` (only the enclosed ones); and ``sym_depth`` along the approach axis. An empty
   count gives 1 (nothing balances) and ``sym_empty`` = 1.
3. Local planarity / force closure: principal directions u_1, u_2, u_3 (variances l1 >= l2 >= l3) of the
   points within ``pca_radius`` of c, at two scales (``pca3``: 3 cm, ``pca6``: 6 cm); for each finger
   direction f_j: ``s{i}_f{j}`` = |u_i . f_j| and ``d{i}_f{j}`` = ((l1 - li) / (l1 - l3) - s_ij)^2, plus the
   shape ratios ``l2_l1``, ``l3_l1``. Fewer than 3 points or l1 - l3 < 1e-12 (degenerate): s = d = 0, ratios
   0 and ``pca{3,6}_degenerate`` = 1.

Everything is vectorised over many configurations: two KD-tree pair queries (``sparse_distance_matrix``, in
C), then NumPy over the neighbour pairs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["FEATURE_VERSION", "CloudIndex", "HandGeometry", "compute_features", "feature_names", "voxel_downsample"]

FEATURE_VERSION = "saxena2008-v1"
VOXEL_M = 0.01
COARSE_VOXEL_M = 0.02
SUPPORT_BAND_M = 0.015
HEIGHT_CAP_M = 0.3
SPHERE_RADII_M = (0.01, 0.02, 0.03, 0.08)
PCA_RADII_M = (0.03, 0.06)


@dataclass(frozen=True)
class HandGeometry:
    """Hand sizes (m) from the metadata: the enclosed box in the hand frame and the hand radius."""

    enclosed_min: tuple[float, float, float]
    enclosed_max: tuple[float, float, float]
    hand_radius: float
    n_directions: int

    @classmethod
    def from_robot(cls, robot) -> HandGeometry:
        v = robot.metadata.enclosed_volume
        return cls(
            (v.approach[0], v.closing[0], v.lateral[0]),
            (v.approach[1], v.closing[1], v.lateral[1]),
            robot.metadata.hand_radius,
            len(robot.metadata.closing_directions),
        )


def voxel_downsample(points: np.ndarray, voxel: float = VOXEL_M) -> np.ndarray:
    """One point (the first) per occupied voxel of side ``voxel`` metres."""
    keys = np.floor(points / voxel).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return points[np.sort(first)]


class CloudIndex:
    """A cloud prepared for feature queries: fine and coarse voxel-reduced points and their KD-trees.

    ``support_z`` (world z of the support surface, m; None when there is none) removes the support plane
    and everything within :data:`SUPPORT_BAND_M` above it from the counted points, as tabletop segmentation
    does, and anchors the height features.
    """

    def __init__(
        self,
        points: np.ndarray,
        voxel: float = VOXEL_M,
        coarse_voxel: float = COARSE_VOXEL_M,
        support_z: float | None = None,
    ):
        points = np.asarray(points, dtype=np.float64)
        self.support_z = support_z
        if support_z is not None:
            above = points[:, 2] > support_z + SUPPORT_BAND_M
            if above.sum() >= 3:
                points = points[above]
        self.points = voxel_downsample(points, voxel)
        self.tree = cKDTree(self.points)
        self.coarse_points = voxel_downsample(self.points, coarse_voxel)
        self.coarse_tree = cKDTree(self.coarse_points)


def feature_names(n_directions: int) -> list[str]:
    names = [f"sphere_r{int(r * 100)}cm" for r in SPHERE_RADII_M] + ["enclosed", "nearest_m"]
    names += ["centre_height_m", "tip_clearance_m"]
    names += ["sym_near", "sym_outside", "sym_enclosed", "sym_depth", "sym_empty"]
    for r in PCA_RADII_M:
        tag = f"pca{int(r * 100)}"
        for j in range(1, n_directions + 1):
            names += [f"{tag}_s{i}_f{j}" for i in (1, 2, 3)] + [f"{tag}_d{i}_f{j}" for i in (1, 2, 3)]
        names += [f"{tag}_l2_l1", f"{tag}_l3_l1", f"{tag}_degenerate"]
    return names


def _asym(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    tot = a + b
    empty = tot == 0
    return np.where(empty, 1.0, np.abs(a - b) / np.maximum(tot, 1)), empty


def compute_features(
    cloud: CloudIndex,
    centres: np.ndarray,
    rotations: np.ndarray,
    directions: np.ndarray,
    hand: HandGeometry,
    fingertips: np.ndarray | None = None,
) -> np.ndarray:
    """Features ``(M, F)`` of M configurations.

    Args:
        cloud: the prepared cloud.
        centres: hand centres ``(M, 3)`` (world, m).
        rotations: hand rotations ``(M, 3, 3)``, columns approach, closing, lateral (world).
        directions: finger closing directions ``(M, J, 3)`` (world, unit).
        hand: the hand's sizes.
        fingertips: fingertip positions ``(M, K, 3)`` (world, m), for ``tip_clearance_m``.
    """
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
    M = len(centres)
    rotations = np.asarray(rotations, dtype=np.float64).reshape(M, 3, 3)
    directions = np.asarray(directions, dtype=np.float64).reshape(M, -1, 3)
    tree, P = cloud.tree, cloud.points
    R = hand.hand_radius
    centre_tree = cKDTree(centres)
    owner, d, dist = _pairs(centre_tree, cloud.coarse_tree, cloud.coarse_points, centres, R)
    fine_owner, fine_d, fine_dist = _pairs(centre_tree, tree, P, centres, PCA_RADII_M[0])
    cols: list[np.ndarray] = []
    for r in SPHERE_RADII_M:  # the small spheres on the fine cloud, the large ones on the coarse cloud
        o, dd = (fine_owner, fine_dist) if r <= PCA_RADII_M[0] + 1e-12 else (owner, dist)
        cols.append(np.log1p(np.bincount(o, weights=dd <= r, minlength=M)))
    nearest, _ = tree.query(centres, distance_upper_bound=R)
    nearest = np.minimum(nearest, R)
    base = cloud.support_z if cloud.support_z is not None else float(cloud.points[:, 2].min())
    height = np.clip(centres[:, 2] - base, -HEIGHT_CAP_M, HEIGHT_CAP_M)
    if fingertips is None:
        clearance = height
    else:
        tips = np.asarray(fingertips, dtype=np.float64).reshape(M, -1, 3)
        clearance = np.clip(tips[:, :, 2].min(axis=1) - base, -HEIGHT_CAP_M, HEIGHT_CAP_M)

    local = np.einsum("kij,ki->kj", rotations.astype(np.float32)[owner], d)  # coordinates in the hand frame
    lo, hi = np.array(hand.enclosed_min), np.array(hand.enclosed_max)
    inside = np.all((local >= lo) & (local <= hi), axis=1)
    n_in = np.bincount(owner, weights=inside, minlength=M)
    cols += [np.log1p(n_in), nearest, height, clearance]

    pos, neg = local[:, 2] > 0, local[:, 2] < 0

    def balance(sel):
        return _asym(
            np.bincount(owner, weights=sel & pos, minlength=M), np.bincount(owner, weights=sel & neg, minlength=M)
        )

    s_near, empty = _asym(np.bincount(owner, weights=pos, minlength=M), np.bincount(owner, weights=neg, minlength=M))
    s_out, _ = balance(~inside)
    s_in, _ = balance(inside)
    s_dep, _ = _asym(
        np.bincount(owner, weights=local[:, 0] > 0, minlength=M),
        np.bincount(owner, weights=local[:, 0] < 0, minlength=M),
    )
    cols += [s_near, s_out, s_in, s_dep, empty.astype(float)]

    coarse_sel = dist <= PCA_RADII_M[1]
    for o, x in ((fine_owner, fine_d), (owner[coarse_sel], d[coarse_sel])):
        cols += _planarity(o, x, M, directions)
    return np.stack(cols, axis=1)


def _pairs(centre_tree: cKDTree, tree: cKDTree, points: np.ndarray, centres: np.ndarray, radius: float):
    """All (configuration, point) pairs within ``radius`` (one C call, no Python lists): owner index
    ``(K,)``, offsets ``(K, 3)`` from the centre, distances ``(K,)``."""
    sdm = centre_tree.sparse_distance_matrix(tree, radius, output_type="ndarray")
    owner, idx = sdm["i"], sdm["j"]
    # float32 halves the memory traffic of the gathers, which dominate; offsets are centimetres
    return owner, points.astype(np.float32)[idx] - centres.astype(np.float32)[owner], sdm["v"]


def _planarity(o: np.ndarray, x: np.ndarray, M: int, directions: np.ndarray) -> list[np.ndarray]:
    """The planarity features of one scale from the pairs (owner ``o``, offsets ``x``)."""
    n = np.bincount(o, minlength=M).astype(float)
    s1 = np.stack([np.bincount(o, weights=x[:, k], minlength=M) for k in range(3)], 1)
    s2 = np.empty((M, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            s2[:, a, b] = s2[:, b, a] = np.bincount(o, weights=x[:, a] * x[:, b], minlength=M)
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
