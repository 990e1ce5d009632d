"""Fitting the learned models from labelled grasps (scikit-learn), and measuring them.

Both parts are L2-regularised logistic regressions on standardised features, the regularisation chosen by
stratified 5-fold cross-validation over C in 10^-3 .. 10^2 (ROC AUC as the criterion), classes weighted to
balance.
The training summary records the data size, class balance, the chosen regularisation, the cross-validated
AUC and, when held-out validation data is given, its ROC AUC and accuracy.
"""

from __future__ import annotations

import numpy as np

from grasp_opt.features import FEATURE_VERSION
from grasp_opt.image_features import IMAGE_FEATURE_VERSION, image_feature_names
from grasp_opt.model import GraspModel, LogisticModel

__all__ = ["evaluate", "fit_logistic", "fit_model"]


def fit_logistic(X: np.ndarray, y: np.ndarray, names: list[str], version: str, seed: int = 0):
    """Fit one part; returns (LogisticModel, summary dict)."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.metrics import roc_auc_score
    from sklearn.model_selection import StratifiedKFold

    X, y = np.asarray(X, float), np.asarray(y).astype(int)
    if len(np.unique(y)) < 2:
        raise ValueError(f"labels hold one class only ({int(y.sum())} of {len(y)} positive): cannot fit")
    mean = X.mean(0)
    scale = X.std(0)
    scale[scale < 1e-9] = 1.0
    Z = (X - mean) / scale
    folds = list(StratifiedKFold(5, shuffle=True, random_state=seed).split(Z, y))
    cv = {}
    for C in np.logspace(-3, 2, 10):
        aucs = []
        for tr, te in folds:
            m = LogisticRegression(C=C, class_weight="balanced", max_iter=5000).fit(Z[tr], y[tr])
            aucs.append(roc_auc_score(y[te], m.decision_function(Z[te])))
        cv[float(C)] = float(np.mean(aucs))
    best = max(cv, key=cv.get)
    clf = LogisticRegression(C=best, class_weight="balanced", max_iter=5000).fit(Z, y)
    model = LogisticModel(clf.coef_[0].copy(), float(clf.intercept_[0]), mean, scale, list(names), version)
    summary = {
        "n": int(len(y)),
        "positives": int(y.sum()),
        "positive_fraction": float(y.mean()),
        "C": best,
        "cv_roc_auc": cv[best],
    }
    return model, summary


def evaluate(model: LogisticModel, X: np.ndarray, y: np.ndarray) -> dict:
    """ROC AUC and accuracy (threshold 0.5) on labelled data."""
    from sklearn.metrics import accuracy_score, roc_auc_score

    y = np.asarray(y).astype(int)
    p = model.prob(np.asarray(X, float))
    out = {"n": int(len(y)), "positive_fraction": float(y.mean()) if len(y) else float("nan")}
    out["roc_auc"] = float(roc_auc_score(y, p)) if len(np.unique(y)) == 2 else float("nan")
    out["accuracy"] = float(accuracy_score(y, p >= 0.5)) if len(y) else float("nan")
    return out


def fit_model(robot: str, train: dict, names: list[str], validation: dict | None = None, seed: int = 0) -> GraspModel:
    """Fit both parts from arrays ``features``, ``image_features``, ``success`` (and optional validation)."""
    score, s_sum = fit_logistic(train["features"], train["success"], names, FEATURE_VERSION, seed)
    image = None
    i_sum = None
    ok = np.all(np.isfinite(train["image_features"]), axis=1)
    if ok.sum() > 20:
        image, i_sum = fit_logistic(
            train["image_features"][ok], train["success"][ok], image_feature_names(), IMAGE_FEATURE_VERSION, seed
        )
    summary = {"grasp_score": s_sum, "image_classifier": i_sum}
    if validation is not None and len(validation["success"]):
        summary["validation"] = {"grasp_score": evaluate(score, validation["features"], validation["success"])}
        vok = np.all(np.isfinite(validation["image_features"]), axis=1)
        if image is not None and vok.any():
            summary["validation"]["image_classifier"] = evaluate(
                image, validation["image_features"][vok], validation["success"][vok]
            )
    return GraspModel(robot, score, image, summary)
