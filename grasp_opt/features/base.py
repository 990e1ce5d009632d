"""What every feature family shares: the hand's sizes, the neighbour pairs of a batch, the family base class.

A batch of M configurations enters through hand frames (centre c, rotation whose columns are approach a,
closing b, lateral l), finger closing directions f_j and fingertip positions, all in the world frame (m).
:class:`FeatureContext` computes, once per batch, the (configuration, point) pairs that the families count:
two KD-tree pair queries in C (the coarse cloud within the hand radius, the fine cloud within the smallest
planarity radius), then each family does NumPy over those pairs.

A :class:`FeatureFamily` carries its feature names and computes its columns; the smooth twin of a family
(a differentiable surrogate for refinement) belongs in the same class, next to :meth:`FeatureFamily.compute`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np
from scipy.spatial import cKDTree

from grasp_opt.cloud import CloudIndex

__all__ = ["PCA_RADII_M", "FeatureContext", "FeatureFamily", "HandGeometry", "SmoothContext", "soft_step"]

PCA_RADII_M = (0.03, 0.06)  # the planarity scales; the fine pair query reaches the smallest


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


def _pairs(centre_tree: cKDTree, tree: cKDTree, points: np.ndarray, centres: np.ndarray, radius: float):
    """All (configuration, point) pairs within ``radius`` (one C call, no Python lists): owner index
    ``(K,)``, offsets ``(3, K)`` from the centre (component-major), distances ``(K,)``."""
    sdm = centre_tree.sparse_distance_matrix(tree, radius, output_type="ndarray")
    owner, idx = sdm["i"], sdm["j"]
    # float32 halves the memory traffic of the gathers, which dominate; offsets are centimetres. Rows of
    # a (3, N) table gathered with np.take are ~4x faster than fancy indexing of (N, 3) rows (same values)
    offsets = np.take(np.ascontiguousarray(points.T, dtype=np.float32), idx, axis=1)
    offsets -= np.take(np.ascontiguousarray(centres.T, dtype=np.float32), owner, axis=1)
    return owner, offsets, sdm["v"]


def _to_hand_frame(rotations: np.ndarray, owner: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """``local[:, k] = rotations[owner[k]].T @ offsets[:, k]`` (float32, component-major ``(3, K)``):
    nine gathered rotation entries and three multiply-adds per row, the same values as
    ``einsum("kij,ki->kj")`` in a third of the time."""
    table = np.ascontiguousarray(rotations.reshape(-1, 9).T, dtype=np.float32)  # (9, M), entry 3 i + j
    rg = np.take(table, owner, axis=1)
    local = np.empty_like(offsets)
    for j in range(3):
        np.multiply(rg[j], offsets[0], out=local[j])
        local[j] += rg[3 + j] * offsets[1]
        local[j] += rg[6 + j] * offsets[2]
    return local


def _inward_float32(lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """The smallest float32 >= each ``lo`` and the largest float32 <= each ``hi`` (float64 bounds)."""
    lo64, hi64 = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    lo32, hi32 = lo64.astype(np.float32), hi64.astype(np.float32)
    lo32 = np.where(lo32.astype(np.float64) < lo64, np.nextafter(lo32, np.float32(np.inf)), lo32)
    hi32 = np.where(hi32.astype(np.float64) > hi64, np.nextafter(hi32, np.float32(-np.inf)), hi32)
    return lo32.astype(np.float32), hi32.astype(np.float32)


@dataclass
class FeatureContext:
    """One batch of configurations and its neighbour pairs (world frame, metres).

    ``owner``/``offsets``/``dist``: pairs with the coarse cloud within the hand radius; ``local``: their
    offsets in the hand frame; ``inside``: whether each lies in the enclosed box. ``fine_*``: pairs with the
    fine cloud within ``PCA_RADII_M[0]``. Offsets and ``local`` are float32 and component-major ``(3, K)``
    (a row per axis: contiguous for the families' per-axis passes).
    """

    cloud: CloudIndex
    hand: HandGeometry
    centres: np.ndarray  # (M, 3)
    rotations: np.ndarray  # (M, 3, 3)
    directions: np.ndarray  # (M, J, 3)
    fingertips: np.ndarray | None  # (M, K, 3)
    owner: np.ndarray
    offsets: np.ndarray
    dist: np.ndarray
    local: np.ndarray
    inside: np.ndarray
    fine_owner: np.ndarray
    fine_offsets: np.ndarray
    fine_dist: np.ndarray

    @property
    def M(self) -> int:
        return len(self.centres)

    @classmethod
    def build(cls, cloud: CloudIndex, hand: HandGeometry, centres, rotations, directions, fingertips=None):
        centres = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
        M = len(centres)
        rotations = np.asarray(rotations, dtype=np.float64).reshape(M, 3, 3)
        directions = np.asarray(directions, dtype=np.float64).reshape(M, -1, 3)
        if fingertips is not None:
            fingertips = np.asarray(fingertips, dtype=np.float64).reshape(M, -1, 3)
        centre_tree = cKDTree(centres)
        owner, d, dist = _pairs(centre_tree, cloud.coarse_tree, cloud.coarse_points, centres, hand.hand_radius)
        fine = _pairs(centre_tree, cloud.tree, cloud.points, centres, PCA_RADII_M[0])
        local = _to_hand_frame(rotations, owner, d)
        # the box test in float32 with thresholds rounded inwards: x >= lo (float64) <=> x >= lo32 for float32 x
        lo32, hi32 = _inward_float32(hand.enclosed_min, hand.enclosed_max)
        inside = (local[0] >= lo32[0]) & (local[0] <= hi32[0])
        for k in (1, 2):
            inside &= (local[k] >= lo32[k]) & (local[k] <= hi32[k])
        return cls(cloud, hand, centres, rotations, directions, fingertips, owner, d, dist, local, inside, *fine)

    def count(self, weights: np.ndarray, fine: bool = False) -> np.ndarray:
        """Per-configuration sum ``(M,)`` of per-pair ``weights`` (coarse pairs, or the fine ones)."""
        return np.bincount(self.fine_owner if fine else self.owner, weights=weights, minlength=self.M)

    def count_codes(self, codes: np.ndarray, n_codes: int, fine: bool = False) -> np.ndarray:
        """Per-configuration counts ``(M, n_codes)`` of the pairs' integer ``codes`` in [0, n_codes): one
        pass for what would be ``n_codes`` boolean :meth:`count` calls (the same integers)."""
        owner = self.fine_owner if fine else self.owner
        return np.bincount(owner * n_codes + codes, minlength=self.M * n_codes).reshape(self.M, n_codes)


# The smooth twins' temperature t (dimensionless) scales three widths; t -> 0 gives the exact features.
TAU_DISTANCE_M = 0.004  # sigmoid width of every distance test (sphere, box face, side of a plane) at t = 1
TAU_COUNT = 1.0  # width, in points, of the count regularisers (empty balance, degenerate neighbourhood) at t = 1
EPS_DISTANCE_M = 1e-6  # keeps sqrt differentiable at a point on the hand centre


def soft_step(x, tau):
    """sigma(x / tau) written with tanh (saturates without inf/inf in its derivative); -> [x > 0] as tau -> 0."""
    return 0.5 * (1.0 + ca.tanh(x / (2.0 * tau)))


def soft_min(values: ca.SX, tau) -> ca.SX:
    """-tau log sum exp(-v / tau) over the entries of ``values`` (<= min, -> min as tau -> 0), shifted by the
    exact min so it never overflows (the shift cancels in value and gradient)."""
    m = ca.mmin(values)
    return m - tau * ca.log(ca.sum1(ca.vec(ca.exp(-(values - m) / tau))))


@dataclass
class SmoothContext:
    """The symbolic twin of :class:`FeatureContext` for ONE configuration (CasADi SX or MX, world frame, m).

    The point sets are fixed-size neighbourhoods (padding has mask 0), chosen once per solve
    (:mod:`grasp_opt.refine.neighbourhood`), so the expression's size does not depend on the cloud:

    - ``fine`` ``(3, Nf)`` / ``fine_mask`` ``(1, Nf)``: fine-cloud points near the hand centre;
    - ``coarse`` ``(3, Nc)`` / ``coarse_mask``: coarse-cloud points within reach of the hand radius;
    - ``base_z``: the support height (or the lowest object point), as :class:`HeightFeatures` uses it;
    - ``t``: the temperature (``tau = t * TAU_DISTANCE_M`` for distances, ``t * TAU_COUNT`` for counts).

    Derived once here and shared by the families: offsets, distances, hand-frame coordinates ``local``
    ``(3, Nc)``, the soft membership ``in_radius`` of the hand-radius ball and ``inside`` of the enclosed box.
    """

    hand: HandGeometry
    centre: ca.SX  # (3, 1)
    rotation: ca.SX  # (3, 3) columns approach, closing, lateral
    directions: ca.SX  # (3, J)
    fingertips: ca.SX  # (3, K)
    fine: ca.SX
    fine_mask: ca.SX
    coarse: ca.SX
    coarse_mask: ca.SX
    base_z: ca.SX
    t: ca.SX

    def __post_init__(self):
        self.tau_d = self.t * TAU_DISTANCE_M
        self.tau_c = self.t * TAU_COUNT
        nf, nc = self.fine.shape[1], self.coarse.shape[1]
        self.fine_offsets = self.fine - ca.repmat(self.centre, 1, nf)
        self.fine_dist = ca.sqrt(ca.sum1(self.fine_offsets**2) + EPS_DISTANCE_M**2)  # (1, Nf)
        self.coarse_offsets = self.coarse - ca.repmat(self.centre, 1, nc)
        self.coarse_dist = ca.sqrt(ca.sum1(self.coarse_offsets**2) + EPS_DISTANCE_M**2)
        self.local = ca.mtimes(self.rotation.T, self.coarse_offsets)  # (3, Nc) hand-frame coordinates
        self.in_radius = self.coarse_mask * soft_step(self.hand.hand_radius - self.coarse_dist, self.tau_d)
        box = self.in_radius
        for k in range(3):
            lo, hi = self.hand.enclosed_min[k], self.hand.enclosed_max[k]
            box = box * soft_step(self.local[k, :] - lo, self.tau_d) * soft_step(hi - self.local[k, :], self.tau_d)
        self.inside = box

    def soft_count(self, weights: ca.SX) -> ca.SX:
        """The sum of per-point soft memberships ``(1, N)``: the smooth count."""
        return ca.sum2(weights)


class FeatureFamily(ABC):
    """A named group of features: :meth:`names` and :meth:`compute` return them in the same order;
    :meth:`smooth` returns their smooth twins (same names, same order) for refinement."""

    name: ClassVar[str]

    @abstractmethod
    def names(self, n_directions: int) -> list[str]:
        """The feature names of this family for a hand with ``n_directions`` closing directions."""

    @abstractmethod
    def compute(self, ctx: FeatureContext) -> list[np.ndarray]:
        """One ``(M,)`` column per name."""

    def smooth(self, sctx: SmoothContext) -> list[ca.SX]:
        """The smooth twin psi~: one scalar SX per name, tending to :meth:`compute`'s value as ``sctx.t`` -> 0."""
        raise NotImplementedError(
            f"feature family {self.name!r} has no smooth twin; refinement needs one (see FeatureFamily.smooth)"
        )
