"""Fitting the learned models from labelled grasps (scikit-learn), and measuring them.

Both parts are L2-regularised logistic regressions on standardised features, the regularisation chosen by
5-fold cross-validation over C in 10^-3 .. 10^2 (ROC AUC as the criterion), classes weighted to balance.
Where the rows carry their scene (``scene_seed``), both parts are fitted for what the planner asks of them, to
rank the grasps *of one scene* (``within_scene``): the weights are fitted on scene-centred features (each
scene's mean subtracted, the fixed-effects form of a conditional logistic regression, so that what separates
easy scenes from hard ones does not take the weights), C is chosen by the within-scene AUC of the held-out
scenes (:func:`grasp_opt.score.evaluation.mean_within_scene_auc`), and the intercept is refitted, the weights
fixed, on the uncentred features (the class-balanced log-loss, as the pooled fit's). The model stays one
logistic regression on the uncentred features (the planner has no scene mean to subtract: a per-scene offset
changes no ranking).
The folds are scene-grouped (:class:`~sklearn.model_selection.StratifiedGroupKFold` on ``scene_seed``): a scene's
grasps share its cloud and object, and neighbouring grasps of one scene (a success and its perturbed copies)
in both the fitting and the scoring part of a fold would flatter the AUC and choose too weak a
regularisation. Data without ``scene_seed`` gets stratified folds over grasps, and the summary says which.
The label is a choice (:data:`grasp_opt.score.datasets.LABELS`): ``robust`` (held through the disturbance),
the default where every grasp holds it, or ``lift`` (lifted and held).
The training summary records the label, the data size, class balance, the folds, the chosen regularisation,
the cross-validated AUC and, when held-out validation data is given, its ROC AUC and accuracy, and the ranking
figures the planner's argmax needs (:func:`grasp_opt.score.evaluation.ranking_report`: the within-scene and pooled
AUC of the grasp score, the image term and their product). The image term's weight in the product is set there, on the
validation grasps (:func:`grasp_opt.score.evaluation.fit_image_weight`; it may be 0); without validation data it
stays 1, the paper's product, and the summary says so.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.optimize import minimize_scalar
from sklearn.linear_model import LogisticRegression
from sklearn.metrics import accuracy_score, roc_auc_score
from sklearn.model_selection import StratifiedGroupKFold, StratifiedKFold
from threadpoolctl import threadpool_limits

from grasp_opt.errors import TrainingDataError
from grasp_opt.score.datasets import default_label, grasp_labels
from grasp_opt.score.evaluation import mean_within_scene_auc, ranking_report
from grasp_opt.score.features import FEATURE_VERSION
from grasp_opt.score.image_features import IMAGE_FEATURE_VERSION, image_feature_names
from grasp_opt.score.model import GraspModel, LogisticModel

__all__ = [
    "CV_FOLDS",
    "LABEL_TEXT",
    "MIN_GRASPS",
    "MIN_PER_CLASS",
    "check_training_data",
    "choose_image_weight",
    "evaluate",
    "fit_logistic",
    "fit_model",
]

MIN_GRASPS = 50  # fewer labelled grasps cannot support 5-fold cross-validation over ~30-55 features
MIN_PER_CLASS = 10  # each of the 5 folds must hold both classes (2 per fold at least) for its ROC AUC
CV_FOLDS = 5  # scene-grouped folds need at least this many scenes
#: What each label means, for the model file and its card.
LABEL_TEXT = {
    "lift": "lift: lifted and held (the harness's success)",
    "robust": "robust: lifted, held, and held through the 6-direction 1 g disturbance",
}


def check_training_data(y: np.ndarray, what: str = "the grasp score") -> None:
    """Raise :class:`TrainingDataError` when labels ``y`` are too few or too unbalanced to fit ``what``."""
    y = np.asarray(y).astype(int)
    n, pos = int(len(y)), int(y.sum())
    neg = n - pos
    if n < MIN_GRASPS or min(pos, neg) < MIN_PER_CLASS:
        kind = "labels hold one class only" if min(pos, neg) == 0 else "too little data"
        raise TrainingDataError(
            f"{kind} to fit {what}: {n} grasps, {pos} successes and {neg} failures; need at least "
            f"{MIN_GRASPS} grasps and {MIN_PER_CLASS} of each class. Label more (grasp-opt dataset --trials N, "
            f"rerun with a larger N to continue the same folder"
            + ("; few successes: add object classes the hand can hold, or more grasps per scene" if pos < neg else "")
            + ")"
        )


def fit_logistic(
    X: np.ndarray,
    y: np.ndarray,
    names: list[str],
    version: str,
    seed: int = 0,
    what: str = "the model",
    groups: np.ndarray | None = None,
    within_scene: bool = False,
):
    """Fit one part; returns (LogisticModel, summary dict). ``groups`` (the rows' scene seeds) makes the
    cross-validation folds scene-grouped; None: stratified folds over rows. ``within_scene`` (needs ``groups``)
    fits the weights on scene-centred features and chooses C by the held-out within-scene AUC (module
    docstring); the model applies to uncentred features as any other. Refuses (:class:`TrainingDataError`)
    fewer than :data:`MIN_GRASPS` grasps, fewer than :data:`MIN_PER_CLASS` of either class, or, with ``groups``,
    fewer than :data:`CV_FOLDS` scenes. A fold whose held-out scenes hold one class has no AUC: it is left out of
    the mean and counted (``cv_folds_used``). The warnings scikit-learn
    raises during the 50 cross-validation fits (ConvergenceWarning and the like) are caught, counted in the
    summary (``sklearn_warnings``: message -> count) and reported by one warning."""
    X, y = np.asarray(X, float), np.asarray(y).astype(int)
    check_training_data(y, what)
    if groups is not None:
        groups = np.asarray(groups)
        if len(groups) != len(y):
            raise TrainingDataError(f"fitting {what}: {len(groups)} scene seeds for {len(y)} grasps")
        n_scenes = len(np.unique(groups))
        if n_scenes < CV_FOLDS:
            raise TrainingDataError(
                f"too few scenes to fit {what}: {n_scenes}; scene-grouped {CV_FOLDS}-fold cross-validation needs "
                f"at least {CV_FOLDS}. Label more scenes (grasp-opt dataset --trials N)"
            )
    if within_scene and groups is None:
        raise TrainingDataError(f"fitting {what} to rank within scenes needs the rows' scene seeds (scene_seed)")

    # the fits are small: BLAS threads only contend; one thread gives the same weights, faster
    with warnings.catch_warnings(record=True) as caught, threadpool_limits(1):
        warnings.simplefilter("always")
        model, summary = _fit(X, y, names, version, seed, groups, within_scene)
    counts: dict[str, int] = {}
    for w in caught:
        if "sklearn" in str(w.filename) or type(w.message).__module__.startswith("sklearn"):
            key = f"{w.category.__name__}: {str(w.message).splitlines()[0][:160]}"
            counts[key] = counts.get(key, 0) + 1
        else:  # not scikit-learn's: pass it on as raised
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    summary["sklearn_warnings"] = counts
    if counts:
        listed = "; ".join(f"{n} x {k}" for k, n in counts.items())
        warnings.warn(f"fitting {what}: scikit-learn warned {sum(counts.values())} times ({listed})", stacklevel=2)
    return model, summary


def cv_folds(y: np.ndarray, groups: np.ndarray | None, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The cross-validation folds (train rows, test rows): scene-grouped and stratified with ``groups``, else
    stratified over rows; only folds whose two parts hold both classes (a fit and an AUC need both)."""
    if groups is None:
        split = StratifiedKFold(CV_FOLDS, shuffle=True, random_state=seed).split(np.zeros(len(y)), y)
    else:
        split = StratifiedGroupKFold(CV_FOLDS, shuffle=True, random_state=seed).split(np.zeros(len(y)), y, groups)
    return [(tr, te) for tr, te in split if len(np.unique(y[tr])) == 2 and len(np.unique(y[te])) == 2]


def _scene_centred(Z: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """``Z`` less the mean of each row's scene (``groups``)."""
    _, inverse, counts = np.unique(groups, return_inverse=True, return_counts=True)
    sums = np.zeros((len(counts), Z.shape[1]))
    np.add.at(sums, inverse, Z)
    return Z - (sums / counts[:, None])[inverse]


def _refit_bias(logit: np.ndarray, y: np.ndarray) -> float:
    """The intercept that, added to the fixed ``logit`` (the uncentred rows' decision values without one),
    minimises the class-balanced log-loss, as the pooled fit's intercept does: a scene-centred fit's weights
    with a bias for the features the planner sees."""
    w = np.where(y, 0.5 / max(y.mean(), 1e-12), 0.5 / max(1.0 - y.mean(), 1e-12))
    sign = np.where(y, 1.0, -1.0)
    res = minimize_scalar(lambda b: float(np.sum(w * np.logaddexp(0.0, -sign * (logit + b)))), bounds=(-50, 50))
    return float(res.x)


def _fit(
    X: np.ndarray,
    y: np.ndarray,
    names: list[str],
    version: str,
    seed: int,
    groups: np.ndarray | None,
    within_scene: bool = False,
):

    mean = X.mean(0)
    scale = X.std(0)
    scale[scale < 1e-9] = 1.0
    Z = (X - mean) / scale
    folds = cv_folds(y, groups, seed)
    if not folds:
        raise TrainingDataError(
            f"no cross-validation fold holds both classes in its held-out scenes ({len(y)} grasps, "
            f"{int(y.sum())} successes, {len(np.unique(groups)) if groups is not None else '-'} scenes): "
            "label more scenes"
        )
    # within_scene: the weights see each scene's grasps relative to the scene's mean (centred over the rows
    # fitted, so a fold's held-out scenes never shape its fit); scored on the uncentred held-out rows
    Zfit = _scene_centred(Z, groups) if within_scene else Z
    cv, cv_pooled = {}, {}
    for C in np.logspace(-3, 2, 10):
        aucs, pooled = [], []
        for tr, te in folds:
            Ztr = _scene_centred(Z[tr], groups[tr]) if within_scene else Z[tr]
            m = LogisticRegression(C=C, class_weight="balanced", max_iter=5000).fit(Ztr, y[tr])
            s_te = m.decision_function(Z[te])
            pooled.append(roc_auc_score(y[te], s_te))
            aucs.append(mean_within_scene_auc(s_te, y[te], groups[te]) if within_scene else pooled[-1])
        cv[float(C)] = float(np.nanmean(aucs))
        cv_pooled[float(C)] = float(np.mean(pooled))
    best = max(cv, key=cv.get)
    clf = LogisticRegression(C=best, class_weight="balanced", max_iter=5000).fit(Zfit, y)
    bias = _refit_bias(Z @ clf.coef_[0], y) if within_scene else float(clf.intercept_[0])
    model = LogisticModel(clf.coef_[0].copy(), bias, mean, scale, list(names), version)
    summary = {
        "n": int(len(y)),
        "positives": int(y.sum()),
        "positive_fraction": float(y.mean()),
        "C": best,
        "cv_roc_auc": cv_pooled[best],
        "cv": f"scene-grouped {CV_FOLDS}-fold ({len(np.unique(groups))} scenes)"
        if groups is not None
        else f"stratified {CV_FOLDS}-fold over grasps (no scene seeds)",
        "cv_folds_used": len(folds),
    }
    if within_scene:
        summary["objective"] = "within-scene: weights fitted on scene-centred features, C by held-out within-scene AUC"
        summary["cv_within_scene_auc"] = cv[best]
    return model, summary


def evaluate(model: LogisticModel, X: np.ndarray, y: np.ndarray) -> dict:
    """ROC AUC and accuracy (threshold 0.5) on labelled data."""
    y = np.asarray(y).astype(int)
    p = model.prob(np.asarray(X, float))
    out = {"n": int(len(y)), "positive_fraction": float(y.mean()) if len(y) else float("nan")}
    out["roc_auc"] = float(roc_auc_score(y, p)) if len(np.unique(y)) == 2 else float("nan")
    out["accuracy"] = float(accuracy_score(y, p >= 0.5)) if len(y) else float("nan")
    return out


def fit_model(
    robot: str,
    train: dict,
    names: list[str],
    validation: dict | None = None,
    seed: int = 0,
    label: str | None = None,
) -> GraspModel:
    """Fit both parts from arrays ``features``, ``image_features``, the labels (``success``, ``robust``) and
    ``scene_seed`` (optional: without it the folds are over grasps), and measure them on the optional
    validation data. ``label`` (:data:`grasp_opt.score.datasets.LABELS`; None: ``robust`` where every training
    grasp holds it, else ``lift``) is the label fitted and measured; it is recorded in the summary."""
    label = default_label(train) if label is None else label
    y = grasp_labels(train, label)
    groups = train.get("scene_seed")
    score, s_sum = fit_logistic(
        train["features"], y, names, FEATURE_VERSION, seed, "the grasp score", groups, within_scene=groups is not None
    )
    image = None
    i_sum = None
    ok = np.all(np.isfinite(train["image_features"]), axis=1)
    try:
        check_training_data(y[ok], "the image classifier")
    except TrainingDataError as exc:  # the grasp score alone is still a model; say why the image part is missing
        i_sum = {"skipped": str(exc)}
    else:
        image, i_sum = fit_logistic(
            train["image_features"][ok],
            y[ok],
            image_feature_names(),
            IMAGE_FEATURE_VERSION,
            seed,
            "the image classifier",
            None if groups is None else groups[ok],
            within_scene=groups is not None,
        )
    summary = {
        "label": label,
        "label_source": LABEL_TEXT[label],
        "scenes": int(len(np.unique(groups))) if groups is not None else None,
        "grasp_score": s_sum,
        "image_classifier": i_sum,
    }
    if "source" in train:  # how the training grasps were chosen (random, explore, the planner's rounds)
        kinds, counts = np.unique(np.asarray(train["source"]), return_counts=True)
        summary["grasp_sources"] = {str(k): int(c) for k, c in zip(kinds, counts, strict=True)}
    model = GraspModel(robot, score, image, summary)
    summary["image_weight"] = {"weight": 1.0, "source": "default: no validation data (the paper's product)"}
    if validation is not None and len(validation["success"]):
        choose_image_weight(model, validation, seed, label)
    return model


def choose_image_weight(model: GraspModel, validation: dict, seed: int = 0, label: str | None = None) -> GraspModel:
    """Measure ``model`` on held-out ``validation`` grasps, labelled by ``label`` (None: the label the model was
    trained on, ``training["label"]``, or ``lift`` for a model that does not record one), and choose its image
    weight there (in place): the
    pooled figures of both parts, the within-scene ranking (:func:`grasp_opt.score.evaluation.ranking_report`)
    and the weight that maximises the within-scene AUC (one-standard-error rule) go to
    ``model.training["validation"]`` and ``model.training["image_weight"]``. The grasp score's and the image
    classifier's weights are not changed. Returns ``model``."""
    if not len(validation["success"]):
        raise TrainingDataError(
            "the validation data hold no grasp: label held-out scenes (grasp-opt dataset --validation)"
        )
    label = label or model.training.get("label", "lift")
    y = grasp_labels(validation, label)
    out = {"label": label, "grasp_score": evaluate(model.grasp_score, validation["features"], y)}
    if model.image_classifier is not None:
        VI = np.asarray(validation["image_features"], float)[:, : len(model.image_classifier.feature_names)]
        vok = np.all(np.isfinite(VI), axis=1)
        if vok.any():
            out["image_classifier"] = evaluate(model.image_classifier, VI[vok], y[vok])
    ranking = ranking_report(model, validation, fit_weight=True, seed=seed, labels=y)
    out["ranking"] = ranking
    model.training["validation"] = out
    model.image_weight = ranking["image_weight"]["weight"]
    model.training["image_weight"] = {"weight": model.image_weight, "source": "validation: max within-scene AUC"}
    return model
