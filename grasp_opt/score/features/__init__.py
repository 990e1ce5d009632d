"""The paper's features psi(R, theta) of a point cloud around hand configurations (docs/math.md).

The cloud enters prepared (:class:`grasp_opt.perception.cloud.CloudIndex`: support plane removed, fine 1 cm and coarse
2 cm voxel clouds, so counts measure surface area rather than sensor density). The features come in
families, one module each, each carrying its names (:data:`FAMILIES`, in column order):

- :mod:`~grasp_opt.score.features.presence`: points near the hand centre and inside the hand;
- :mod:`~grasp_opt.score.features.height`: the hand centre's and fingertips' heights above the support;
- :mod:`~grasp_opt.score.features.symmetry`: balance of the points between the fingers;
- :mod:`~grasp_opt.score.features.planarity` at 3 cm and 6 cm: the local principal directions against the
  finger closing directions.

:func:`compute_features` evaluates every family over many configurations at once (one compiled pass per
cloud, :mod:`~grasp_opt.score.features.tally`, shared by all families, then NumPy over its per-configuration
tallies). The definition has a version, :data:`FEATURE_VERSION`; models store it.
"""

from __future__ import annotations

import numpy as np

from grasp_opt.perception.cloud import CloudIndex
from grasp_opt.score.features.family import PCA_RADII_M, FeatureContext, FeatureFamily, HandGeometry, SmoothContext
from grasp_opt.score.features.height import HeightFeatures
from grasp_opt.score.features.planarity import PlanarityFeatures
from grasp_opt.score.features.presence import PresenceFeatures
from grasp_opt.score.features.symmetry import SymmetryFeatures

__all__ = [
    "FAMILIES",
    "FEATURE_VERSION",
    "FeatureContext",
    "FeatureFamily",
    "HandGeometry",
    "SmoothContext",
    "compute_features",
    "feature_family",
    "feature_names",
    "robot_features",
    "smooth_features",
]

FEATURE_VERSION = "saxena2008-v1"

FAMILIES: tuple[FeatureFamily, ...] = (
    PresenceFeatures(),
    HeightFeatures(),
    SymmetryFeatures(),
    PlanarityFeatures(PCA_RADII_M[0]),
    PlanarityFeatures(PCA_RADII_M[1]),
)


def feature_family(name: str) -> FeatureFamily:
    """The first family called ``name``; the error lists the known names."""
    for f in FAMILIES:
        if f.name == name:
            return f
    raise KeyError(f"unknown feature family {name!r}; known: {', '.join(dict.fromkeys(f.name for f in FAMILIES))}")


def feature_names(n_directions: int) -> list[str]:
    """Every feature's name, in column order, for a hand with ``n_directions`` closing directions."""
    return [n for f in FAMILIES for n in f.names(n_directions)]


def compute_features(
    cloud: CloudIndex,
    centres: np.ndarray,
    rotations: np.ndarray,
    directions: np.ndarray,
    hand: HandGeometry,
    fingertips: np.ndarray | None = None,
) -> np.ndarray:
    """Features ``(M, F)`` of M configurations, columns in :func:`feature_names` order.

    Args:
        cloud: the prepared cloud.
        centres: hand centres ``(M, 3)`` (world, m).
        rotations: hand rotations ``(M, 3, 3)``, columns approach, closing, lateral (world).
        directions: finger closing directions ``(M, J, 3)`` (world, unit).
        hand: the hand's sizes.
        fingertips: fingertip positions ``(M, K, 3)`` (world, m), for ``tip_clearance_m``.
    """
    ctx = FeatureContext.build(cloud, hand, centres, rotations, directions, fingertips)
    cols = [c for family in FAMILIES for c in family.compute(ctx)]
    return np.stack(cols, axis=1)


def smooth_features(sctx: SmoothContext) -> list:
    """The smooth twins psi~ (CasADi SX scalars) of one configuration, in :func:`feature_names` order."""
    return [c for family in FAMILIES for c in family.smooth(sctx)]


def robot_features(robot, cloud: CloudIndex, theta: np.ndarray) -> np.ndarray:
    """The features of configurations ``theta`` ``(n, dof)`` of ``robot`` (its base placed) on ``cloud``."""
    theta = np.asarray(theta, dtype=np.float64).reshape(-1, robot.dof)
    n = len(theta)
    if n == 0:
        return np.zeros((0, len(feature_names(len(robot.metadata.closing_directions)))))
    T = np.array([robot.hand_pose(th) for th in theta])
    dirs = np.array([robot.closing_directions(th) for th in theta])
    tips = np.array([robot.fingertip_positions(th) for th in theta])
    return compute_features(cloud, T[:, :3, 3], T[:, :3, :3], dirs, HandGeometry.from_robot(robot), tips)
