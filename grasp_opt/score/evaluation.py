"""How well a score serves the planner's argmax, on labelled grasps: the within-scene ranking AUC.

The planner executes the best-scored grasp of each scene, so what matters is how a score orders the grasps
*of one scene*, not how it separates grasps pooled over scenes (a score can separate easy scenes from hard
ones and still pick at chance inside each). Two figures, both ROC AUCs (0.5 = chance):

- ``pooled``: the AUC over all grasps together;
- ``within_scene``: the mean over scenes of the AUC among that scene's grasps, over the scenes that hold
  both labels (the others cannot be ranked and are counted in ``scenes_skipped``), with a 95% interval
  from a bootstrap over those scenes.

:func:`ranking_report` gives both for the grasp score log P(y=1 | theta, R), the image term
log P(y=1 | theta, I) and their product log P_R + w log P_I. The weight ``w`` of the image term is set on
validation data by :func:`fit_image_weight` (the within-scene AUC maximised over a grid, with
the one-standard-error rule: an image term whose gain is within the validation noise gets 0), and
its out-of-sample effect is measured by fitting ``w`` on half of the scenes and scoring the other half
(:func:`cross_fitted_within_scene_auc`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import rankdata

from grasp_opt.score.image_term import LOG_HALF

__all__ = [
    "IMAGE_WEIGHT_GRID",
    "AucSummary",
    "cross_fitted_within_scene_auc",
    "fit_image_weight",
    "format_ranking",
    "image_log_prob",
    "mean_within_scene_auc",
    "pooled_auc",
    "ranking_report",
    "within_scene_auc",
]

#: The weights of the image term tried by :func:`fit_image_weight` (0 switches the image term off).
IMAGE_WEIGHT_GRID = tuple(float(w) for w in np.round(np.linspace(0.0, 3.0, 31), 2))


def _auc(score: np.ndarray, y: np.ndarray) -> float:
    """ROC AUC (ties count half) by ranks; NaN without both labels."""
    y = np.asarray(y, bool)
    n_pos, n_neg = int(y.sum()), int((~y).sum())
    if n_pos == 0 or n_neg == 0:
        return float("nan")

    r = rankdata(np.asarray(score, float))
    return float((r[y].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


def pooled_auc(score: np.ndarray, y: np.ndarray) -> float:
    """ROC AUC of ``score`` against the labels ``y`` over all grasps (NaN without both labels)."""
    return _auc(score, y)


@dataclass(frozen=True)
class AucSummary:
    """A score's ranking figures on labelled grasps (see the module docstring); NaN where undefined."""

    pooled: float
    within_scene: float
    within_scene_low: float  # 95% bootstrap interval over scenes
    within_scene_high: float
    scenes_ranked: int  # scenes holding both labels
    scenes_skipped: int  # scenes with one label only
    n: int

    @property
    def at_chance(self) -> bool:
        """Whether the within-scene interval holds 0.5 (or nothing could be ranked)."""
        return not (self.within_scene_low > 0.5 or self.within_scene_high < 0.5)

    def to_json(self) -> dict:
        return {**asdict(self), "at_chance": self.at_chance}


def _per_scene_aucs(score, y, scene) -> np.ndarray:
    score, y, scene = np.asarray(score, float), np.asarray(y, bool), np.asarray(scene)
    if not (len(score) == len(y) == len(scene)):
        raise ValueError(f"score, labels and scene ids must align; got {len(score)}, {len(y)} and {len(scene)} rows")
    out = [_auc(score[scene == s], y[scene == s]) for s in np.unique(scene)]
    return np.array(out, float)


def within_scene_auc(
    score: np.ndarray, y: np.ndarray, scene: np.ndarray, n_bootstrap: int = 1000, seed: int = 0
) -> AucSummary:
    """The within-scene and pooled ROC AUC of ``score`` (higher = better) against ``y``; ``scene`` holds
    each grasp's scene id (e.g. the shards' ``scene_seed``)."""
    per = _per_scene_aucs(score, y, scene)
    ranked = per[np.isfinite(per)]
    mean = float(ranked.mean()) if len(ranked) else float("nan")
    low = high = float("nan")
    if len(ranked) >= 2:
        rng = np.random.default_rng(seed)
        boot = ranked[rng.integers(len(ranked), size=(n_bootstrap, len(ranked)))].mean(1)
        low, high = (float(x) for x in np.percentile(boot, [2.5, 97.5]))
    return AucSummary(pooled_auc(score, y), mean, low, high, len(ranked), len(per) - len(ranked), len(y))


def mean_within_scene_auc(score, y, scene) -> float:
    """The mean over scenes holding both labels of the AUC among that scene's grasps (NaN without such a
    scene): :func:`within_scene_auc`'s figure without its interval."""
    per = _per_scene_aucs(score, y, scene)
    per = per[np.isfinite(per)]
    return float(per.mean()) if len(per) else float("nan")


def fit_image_weight(
    log_p_cloud: np.ndarray,
    log_p_image: np.ndarray,
    y: np.ndarray,
    scene: np.ndarray,
    grid: tuple[float, ...] = IMAGE_WEIGHT_GRID,
    one_standard_error: bool = True,
) -> tuple[float, dict[float, float]]:
    """The weight ``w`` of the image term in log P_R + w log P_I chosen on these (validation) grasps, and
    the within-scene AUC at every weight of ``grid``.

    The best weight maximises the within-scene AUC; with ``one_standard_error`` (the one-standard-error
    rule) the answer is the smallest weight whose AUC is within one standard error (over scenes) of the
    best, so that an image term whose gain is within the noise of the validation set gets 0 rather than a
    weight fitted to that noise. Ties go to the smallest weight. Without a rankable scene the answer is 1
    (the paper's product)."""
    lc, li = np.asarray(log_p_cloud, float), np.asarray(log_p_image, float)
    per = {float(w): _per_scene_aucs(lc + w * li, y, scene) for w in grid}
    curve = {w: float(np.nanmean(a)) if np.isfinite(a).any() else float("nan") for w, a in per.items()}
    finite = {w: a for w, a in curve.items() if np.isfinite(a)}
    if not finite:
        return 1.0, curve
    best_w = max(finite, key=lambda w: (finite[w], -w))
    best = finite[best_w]
    tol = 1e-12
    if one_standard_error:
        ranked = per[best_w][np.isfinite(per[best_w])]
        if len(ranked) >= 2:
            tol = float(ranked.std(ddof=1) / np.sqrt(len(ranked)))
    return min(w for w, a in finite.items() if a >= best - tol), curve


def cross_fitted_within_scene_auc(
    log_p_cloud: np.ndarray, log_p_image: np.ndarray, y: np.ndarray, scene: np.ndarray, folds: int = 2, seed: int = 0
) -> dict:
    """The within-scene AUC of the product with ``w`` fitted on the other folds of scenes (an out-of-sample
    figure for the fitted weight): ``{"within_scene": mean over scenes, "weights": w per fold}``."""
    lc, li, y, scene = (np.asarray(a) for a in (log_p_cloud, log_p_image, y, scene))
    scenes = np.unique(scene)
    rng = np.random.default_rng(seed)
    fold_of = dict(zip(scenes.tolist(), rng.permutation(len(scenes)) % folds, strict=True))
    f = np.array([fold_of[s] for s in scene.tolist()])
    aucs, weights = [], []
    for k in range(folds):
        fit, test = f != k, f == k
        if not fit.any() or not test.any():
            continue
        w, _ = fit_image_weight(lc[fit], li[fit], y[fit], scene[fit])
        weights.append(w)
        per = _per_scene_aucs(lc[test] + w * li[test], y[test], scene[test])
        aucs.extend(per[np.isfinite(per)].tolist())
    return {"within_scene": float(np.mean(aucs)) if aucs else float("nan"), "scenes": len(aucs), "weights": weights}


def image_log_prob(classifier, image_features: np.ndarray) -> np.ndarray:
    """log P(y=1 | I) of stored image features, as the planner's image term gives it: uniform (log 0.5)
    without a classifier and for rows without image features (NaN: the hand centre outside the image)."""
    X = np.asarray(image_features, float)
    if classifier is not None and X.ndim == 2:
        X = X[:, : len(classifier.feature_names)]  # an older version's classifier reads the leading columns
    out = np.full(len(X), LOG_HALF)
    ok = np.all(np.isfinite(X), axis=1) if X.ndim == 2 else np.zeros(len(X), bool)
    if classifier is not None and ok.any():
        out[ok] = classifier.log_prob(X[ok])
    return out


def ranking_report(model, data: dict, fit_weight: bool = True, seed: int = 0, labels: np.ndarray | None = None) -> dict:
    """The ranking figures of a :class:`~grasp_opt.score.model.GraspModel` on labelled grasps ``data`` (arrays
    ``features``, ``image_features``, ``success``, ``scene_seed``, as :func:`grasp_opt.score.datasets.load_dataset`
    gives them; ``labels`` in place of ``success``, e.g. the robust ones): per term (``grasp_score``,
    ``image_term``, ``product``) an :class:`AucSummary` as JSON; with ``fit_weight`` the fitted image weight, its
    curve and its cross-fitted AUC (``image_weight``); the product uses the fitted weight, else the model's."""
    y = np.asarray(data["success"] if labels is None else labels, bool)
    scene = np.asarray(data["scene_seed"])
    lc = model.grasp_score.log_prob(data["features"])
    li = image_log_prob(model.image_classifier, data["image_features"])
    out: dict = {}
    if fit_weight:
        w, curve = fit_image_weight(lc, li, y, scene)
        out["image_weight"] = {
            "weight": w,
            "within_scene_by_weight": {str(k): v for k, v in curve.items()},
            "cross_fitted": cross_fitted_within_scene_auc(lc, li, y, scene, seed=seed),
            "note": "weight chosen on these grasps (in-sample, one-standard-error rule); cross_fitted: chosen on "
            "half the scenes, scored on the other half",
        }
    else:
        w = float(getattr(model, "image_weight", 1.0))
    out["grasp_score"] = within_scene_auc(lc, y, scene, seed=seed).to_json()
    out["image_term"] = within_scene_auc(li, y, scene, seed=seed).to_json()
    out["product"] = {**within_scene_auc(lc + w * li, y, scene, seed=seed).to_json(), "image_weight": w}
    out["product_w1"] = {**within_scene_auc(lc + li, y, scene, seed=seed).to_json(), "image_weight": 1.0}
    return out


def format_ranking(report: dict, where: str = "validation") -> str:
    """A few lines of :func:`ranking_report`'s figures for people (``grasp-opt train`` prints them)."""

    def line(name: str, r: dict) -> str:
        return (
            f"  {name:<28} within-scene AUC {r['within_scene']:.3f} [{r['within_scene_low']:.3f}, "
            f"{r['within_scene_high']:.3f}] over {r['scenes_ranked']} scenes ({r['scenes_skipped']} with one "
            f"label), pooled AUC {r['pooled']:.3f}" + ("  (at chance)" if r["at_chance"] else "")
        )

    w = report["product"]["image_weight"]
    lines = [f"ranking on {where} grasps (what the argmax needs):", line("grasp score", report["grasp_score"]),
             line("image term", report["image_term"]), line(f"product (image weight {w:g})", report["product"]),
             line("product (image weight 1)", report["product_w1"])]  # fmt: skip
    if "image_weight" in report:
        cf = report["image_weight"]["cross_fitted"]
        lines.append(
            f"  image weight {w:g} chosen on {where} (max within-scene AUC, one-SE rule, grid 0..3); fitted on "
            f"half the scenes and scored on the other half: {cf['within_scene']:.3f} (weights {cf['weights']})"
        )
    if report["image_term"]["at_chance"]:
        lines.append("  the image classifier ranks at chance within scenes")
    return "\n".join(lines)
