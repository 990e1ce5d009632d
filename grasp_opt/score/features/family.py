"""What every feature family shares: the hand's sizes, the cloud's tallies around a batch, the family base class.

A batch of M configurations enters through hand frames (centre c, rotation whose columns are approach a,
closing b, lateral l), finger closing directions f_j and fingertip positions, all in the world frame (m).
:class:`FeatureContext` computes, once per batch, what the families count: one compiled pass per cloud
(:mod:`grasp_opt.score.features.tally`: the coarse cloud within the hand radius, the fine cloud within the
smallest planarity radius) tallies counts, side codes and covariance moments per configuration, then each
family does NumPy over those ``(M, ...)`` tallies.

A :class:`FeatureFamily` carries its feature names and computes its columns; the smooth twin of a family
(a differentiable surrogate for refinement) belongs in the same class, next to :meth:`FeatureFamily.compute`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from grasp_opt.perception.cloud import CloudIndex
from grasp_opt.score.features.tally import Tallies, tally

__all__ = [
    "PCA_RADII_M",
    "SPHERE_RADII_M",
    "FeatureContext",
    "FeatureFamily",
    "HandGeometry",
    "SmoothContext",
    "soft_step",
]

PCA_RADII_M = (0.03, 0.06)  # the planarity scales: the fine cloud's tally reaches the smallest
SPHERE_RADII_M = (0.01, 0.02, 0.03, 0.08)  # presence: fine-cloud spheres up to PCA_RADII_M[0], coarse beyond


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


@dataclass
class FeatureContext:
    """One batch of M configurations and the cloud's tallies around them (world frame, metres).

    ``fine``: the fine cloud's points within ``PCA_RADII_M[0]`` of each centre (``within``: the fine
    :data:`SPHERE_RADII_M`; ``moments``: the whole ball, for the 3 cm planarity). ``coarse``: the coarse
    cloud's points within the hand radius (``within``: the coarse :data:`SPHERE_RADII_M`; ``codes``: enclosed
    and sides, for presence and symmetry; ``moments``: within ``PCA_RADII_M[1]``). See
    :mod:`grasp_opt.score.features.tally`.
    """

    cloud: CloudIndex
    hand: HandGeometry
    centres: np.ndarray  # (M, 3)
    rotations: np.ndarray  # (M, 3, 3)
    directions: np.ndarray  # (M, J, 3)
    fingertips: np.ndarray | None  # (M, K, 3)
    fine: Tallies
    coarse: Tallies

    @property
    def M(self) -> int:
        return len(self.centres)

    @classmethod
    def build(cls, cloud: CloudIndex, hand: HandGeometry, centres, rotations, directions, fingertips=None):
        centres = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
        M = len(centres)
        rotations = np.asarray(rotations, dtype=np.float64).reshape(M, 3, 3)
        directions = np.asarray(directions, dtype=np.float64)
        directions = directions.reshape(M, -1, 3) if M else directions.reshape(0, hand.n_directions, 3)
        if fingertips is not None:
            fingertips = np.asarray(fingertips, dtype=np.float64)
            fingertips = fingertips.reshape(M, -1, 3) if M else fingertips.reshape(0, 0, 3)
        box = (hand.enclosed_min, hand.enclosed_max)
        r_fine = PCA_RADII_M[0]
        fine_radii = tuple(r for r in SPHERE_RADII_M if r <= r_fine + 1e-12)
        coarse_radii = tuple(r for r in SPHERE_RADII_M if r > r_fine + 1e-12)
        fine = tally(cloud.grid("fine", r_fine), centres, rotations, r_fine, fine_radii, r_fine, *box)
        R = hand.hand_radius
        coarse = tally(cloud.grid("coarse", R), centres, rotations, R, coarse_radii, PCA_RADII_M[1], *box)
        return cls(cloud, hand, centres, rotations, directions, fingertips, fine, coarse)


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
