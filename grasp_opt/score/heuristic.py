"""A heuristic score grasp score for a robot without a trained model.

The heuristic score is a :class:`~grasp_opt.score.model.GraspModel` built in code: the same features as a trained model
(:func:`grasp_opt.score.features.feature_names`), scored by a logistic model whose weights are stated here, in the
features' own units, instead of learned. It ranks configurations by what makes a grasp likely for any hand:

- points enclosed between the fingers, and the surface close to the hand centre;
- the object balanced between the fingers;
- the fingers closing along the surface's small-variance direction (its normal: a pinch across a plate or a
  wall), not along its long direction, where they slide;
- enough surface within 3 cm of the hand centre to close on.

It has no image classifier: the image term is uniform (log 0.5) and candidates come from the cloud. Its
ranking is a heuristic, not a measured probability: :func:`heuristic_model` builds it, and the
planner uses it, with a :class:`NoTrainedModelWarning`, when a robot has no shipped model and none is
given. Train a model for the robot (``grasp-opt dataset`` and ``grasp-opt train``, docs/training.md) to
replace it.

How to read a weight: ``logit = bias + sum_i weight_i * (x_i - ref_i) / unit_i``; a weight of +1 per unit
multiplies the odds by e (2.7) per unit of the feature. The weights are stored as
``LogisticModel(weights, bias, mean=ref, scale=unit)``, so a saved heuristic score reads the same as this table.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from grasp_opt.score.features import FEATURE_VERSION, feature_names
from grasp_opt.score.model import GraspModel, LogisticModel

__all__ = [
    "HEURISTIC_BIAS",
    "HEURISTIC_TERMS",
    "NoTrainedModelWarning",
    "HeuristicTerm",
    "heuristic_model",
    "warn_no_model",
]


class NoTrainedModelWarning(UserWarning):
    """The planner runs on the heuristic score because the robot has no trained model (grasp_opt.score.heuristic)."""


@dataclass(frozen=True)
class HeuristicTerm:
    """One feature's weight in the heuristic score: ``weight * (x - ref) / unit``; ``per_finger`` divides the weight
    over the closing directions (the name holds ``{j}``, one column per direction)."""

    feature: str
    weight: float
    unit: float
    why: str
    ref: float = 0.0
    per_finger: bool = False


#: The heuristic score's terms; every feature not named here has weight 0.
HEURISTIC_TERMS: tuple[HeuristicTerm, ...] = (
    HeuristicTerm("enclosed", +1.0, 1.0,
              "points enclosed between the open fingers (log(1 + count)): +1 per e-fold more points; a hand "
              "closing on nothing cannot hold anything"),
    HeuristicTerm("sphere_r2cm", +0.5, 1.0,
              "points within 2 cm of the hand centre (log(1 + count)): the centre sits on the object"),
    HeuristicTerm("nearest_m", -0.5, 0.01,
              "distance from the hand centre to the nearest point: -0.5 per cm; the centre near the surface"),
    HeuristicTerm("tip_clearance_m", -0.1, 0.01,
              "lowest fingertip's height above the support: -0.1 per cm. Fingertips below the support are "
              "already rejected by the sampler (SamplerConfig.support_tolerance), so the linear term only "
              "prefers grasps that reach down around the object over those pinching its top edge (both "
              "shipped trained models learned a negative weight here)"),
    HeuristicTerm("sym_near", -0.5, 1.0,
              "imbalance |N - N'| / (N + N') of the points within the hand radius across the closing plane"),
    HeuristicTerm("sym_enclosed", -1.0, 1.0,
              "imbalance of the enclosed points between the fingers: balanced symmetry, the object's mass "
              "between the fingers, not beside one of them"),
    HeuristicTerm("sym_empty", -2.0, 1.0, "nothing within the hand radius (1) at all"),
    HeuristicTerm("pca3_s3_f{j}", +1.0, 1.0,
              "|u3 . f_j| at 3 cm: the fingers close along the local surface's small-variance direction "
              "(its normal), squeezing across the surface", per_finger=True),
    HeuristicTerm("pca3_s1_f{j}", -0.5, 1.0,
              "|u1 . f_j| at 3 cm: closing along the surface's long direction, where the fingers slide",
              per_finger=True),
    HeuristicTerm("pca6_s3_f{j}", +0.5, 1.0, "as pca3_s3 at the 6 cm scale (the object's overall shape)",
              per_finger=True),
    HeuristicTerm("pca6_s1_f{j}", -0.25, 1.0, "as pca3_s1 at the 6 cm scale", per_finger=True),
    HeuristicTerm("pca3_degenerate", -1.0, 1.0,
              "fewer than 3 points within 3 cm of the centre: nothing to close on"),
)  # fmt: skip

#: Logit of a configuration whose features are all at their reference values (P = 0.12); it does not change
#: the ranking within one observation (the image term is uniform without an image classifier).
HEURISTIC_BIAS = -2.0


def _n_directions(robot_or_n_directions) -> tuple[int, str]:
    if isinstance(robot_or_n_directions, bool):
        raise TypeError("heuristic_model takes a Robot or a number of closing directions, not a bool")
    if isinstance(robot_or_n_directions, int | np.integer):
        n = int(robot_or_n_directions)
        name = ""
    else:
        meta = getattr(robot_or_n_directions, "metadata", None)
        if meta is None:
            raise TypeError(
                f"heuristic_model takes a kinematics.Robot or a number of closing directions; got "
                f"{type(robot_or_n_directions).__name__}"
            )
        n = len(meta.closing_directions)
        name = str(robot_or_n_directions.name)
    if n < 1:
        raise ValueError(f"a hand has at least one closing direction; got {n}")
    return n, name


def heuristic_model(robot_or_n_directions):
    """The heuristic score as a :class:`~grasp_opt.score.model.GraspModel` for a robot (or a hand with that many closing
    directions): the weights of :data:`HEURISTIC_TERMS`, bias :data:`HEURISTIC_BIAS`, no image classifier;
    ``training["kind"] == "heuristic"``."""
    n, robot_name = _n_directions(robot_or_n_directions)
    names = feature_names(n)
    col = {f: i for i, f in enumerate(names)}
    weights = np.zeros(len(names))
    ref = np.zeros(len(names))
    unit = np.ones(len(names))
    for term in HEURISTIC_TERMS:
        cols = [term.feature.format(j=j) for j in range(1, n + 1)] if term.per_finger else [term.feature]
        for c in cols:
            i = col[c]  # a KeyError here means HEURISTIC_TERMS names a feature that no longer exists (tested)
            weights[i] = term.weight / (n if term.per_finger else 1)
            ref[i], unit[i] = term.ref, term.unit
    score = LogisticModel(weights, HEURISTIC_BIAS, ref, unit, names, FEATURE_VERSION)
    training = {
        "kind": "heuristic",
        "note": "weights stated in grasp_opt/score/heuristic.py, not learned; train a model to replace it "
        "(docs/training.md)",
    }
    return GraspModel(robot_name, score, None, training)


def warn_no_model(robot_name: str, missing: str, stacklevel: int = 3) -> None:
    """Warn (:class:`NoTrainedModelWarning`) that ``robot_name`` plans with the heuristic score."""
    warnings.warn(
        NoTrainedModelWarning(
            f"robot {robot_name!r} has no trained grasp model ({missing}): planning with the heuristic score "
            "(grasp_opt/score/heuristic.py), a heuristic score. Train one: `grasp-opt dataset --robot ROBOT --out DATA "
            "--trials 2000`, then `grasp-opt train --data DATA --out model.json`, and pass it as model=... or "
            "--model model.json (docs/training.md)"
        ),
        stacklevel=stacklevel,
    )
