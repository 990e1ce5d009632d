"""Ranking figures for the argmax (grasp_opt.score.evaluation), the image weight set from validation, stored in
the model JSON and used by the planner's score."""

from __future__ import annotations

import json

import numpy as np
import pytest

from grasp_opt.errors import ModelFileError
from grasp_opt.score.evaluation import (
    IMAGE_WEIGHT_GRID,
    cross_fitted_within_scene_auc,
    fit_image_weight,
    format_ranking,
    image_log_prob,
    pooled_auc,
    ranking_report,
    within_scene_auc,
)
from grasp_opt.score.image_term import LOG_HALF
from grasp_opt.score.model import GraspModel, LogisticModel, default_model_path
from grasp_opt.score.training import fit_model


def test_auc_matches_sklearn_with_ties():
    from sklearn.metrics import roc_auc_score

    rng = np.random.default_rng(0)
    s = np.round(rng.normal(size=300), 1)  # many ties
    y = rng.random(300) < 0.3
    assert pooled_auc(s, y) == pytest.approx(roc_auc_score(y, s), abs=1e-12)
    assert np.isnan(pooled_auc(s, np.zeros(300, bool)))


def test_within_scene_differs_from_pooled():
    rng = np.random.default_rng(1)
    scene = np.repeat(np.arange(40), 10)
    easy = (scene % 2 == 0).astype(float)  # half the scenes are easy: most of their grasps succeed
    y = rng.random(400) < np.where(easy > 0, 0.8, 0.2)
    # a score that knows which scenes are easy but nothing inside a scene
    by_scene = easy + 0.001 * rng.normal(size=400)
    r = within_scene_auc(by_scene, y, scene)
    assert r.pooled > 0.75 and abs(r.within_scene - 0.5) < 0.1 and r.at_chance
    # a score that orders every scene right but puts the easy scenes low
    inside = y.astype(float) - 5 * easy
    r = within_scene_auc(inside, y, scene)
    assert r.within_scene == 1.0 and r.pooled < 0.6 and not r.at_chance
    assert r.within_scene_low == 1.0
    # scenes with one label only are skipped and counted
    y1 = y.copy()
    y1[scene == 0] = False
    r = within_scene_auc(inside, y1, scene)
    assert r.scenes_ranked + r.scenes_skipped == 40 and r.scenes_skipped >= 1
    with pytest.raises(ValueError, match="must align"):
        within_scene_auc(inside, y, scene[:-1])


def _two_terms(rng, n_scenes=80, per=10, image_signal=1.0):
    scene = np.repeat(np.arange(n_scenes), per)
    a, b = rng.normal(size=(2, len(scene)))
    y = rng.random(len(scene)) < 1 / (1 + np.exp(-(1.5 * a + image_signal * b - 1.0)))
    lc = -np.logaddexp(0, -(a + 0.3 * rng.normal(size=len(scene))))
    li = -np.logaddexp(0, -b)
    return lc, li, y, scene


def test_image_weight_follows_the_image_terms_worth():
    rng = np.random.default_rng(2)
    w, curve = fit_image_weight(*_two_terms(rng, image_signal=1.0))
    assert 0.0 < w <= 3.0 and curve[w] > curve[0.0] + 0.02 and set(curve) == set(IMAGE_WEIGHT_GRID)
    assert fit_image_weight(*_two_terms(np.random.default_rng(2)), one_standard_error=False)[0] >= w  # shrunk
    w0, curve0 = fit_image_weight(*_two_terms(rng, image_signal=-0.5))  # a misleading image term
    assert w0 == 0.0
    lc, li, y, scene = _two_terms(rng, image_signal=0.0)
    w_const, _ = fit_image_weight(lc, np.full_like(li, LOG_HALF), y, scene)  # a constant term: ties -> 0
    assert w_const == 0.0
    cf = cross_fitted_within_scene_auc(*_two_terms(rng, image_signal=1.0))
    assert cf["within_scene"] > 0.7 and len(cf["weights"]) == 2 and min(cf["weights"]) > 0


def _logistic(names, w, version):
    n = len(names)
    return LogisticModel(np.asarray(w, float), 0.0, np.zeros(n), np.ones(n), list(names), version)


def test_model_json_image_weight_round_trip_and_old_files(tmp_path):
    m = GraspModel.load(default_model_path("katana_gripper"))
    assert m.image_weight == m.training["image_weight"]["weight"]  # the shipped model's, fitted on validation
    m.image_weight = 0.25
    m.save(tmp_path / "m.json")
    assert GraspModel.load(tmp_path / "m.json").image_weight == 0.25
    raw = json.loads((tmp_path / "m.json").read_text())
    del raw["image_weight"]
    (tmp_path / "old.json").write_text(json.dumps(raw))
    assert GraspModel.load(tmp_path / "old.json").image_weight == 1.0
    raw["image_weight"] = -1
    (tmp_path / "bad.json").write_text(json.dumps(raw))
    with pytest.raises(ModelFileError, match="image_weight must be a non-negative number"):
        GraspModel.load(tmp_path / "bad.json")


def test_fit_model_sets_the_weight_from_validation_and_reports_ranking():
    from grasp_opt.score.image_features import IMAGE_FEATURE_VERSION, image_feature_names

    rng = np.random.default_rng(3)
    names = [f"f{i}" for i in range(4)]

    def data(n_scenes, image_signal):
        scene = np.repeat(np.arange(n_scenes), 8)
        X = rng.normal(size=(len(scene), 4))
        IF = rng.normal(size=(len(scene), len(image_feature_names())))
        logit = 1.5 * X[:, 0] + image_signal * IF[:, 0] - 1.0
        y = rng.random(len(scene)) < 1 / (1 + np.exp(-logit))
        IF[::17] = np.nan  # some hand centres outside the image
        return {"features": X, "image_features": IF, "success": y, "scene_seed": scene}

    model = fit_model("katana_gripper", data(60, 0.0), names, data(40, 0.0))
    rk = model.training["validation"]["ranking"]
    assert model.training["image_weight"]["weight"] == model.image_weight == rk["image_weight"]["weight"]
    assert rk["grasp_score"]["within_scene"] > 0.7 and rk["image_term"]["at_chance"]
    assert model.image_weight < 1.0  # an image term without signal gets a small weight, not the assumed 1
    text = format_ranking(rk)
    assert "within-scene AUC" in text and "image classifier ranks at chance" in text
    json.dumps(model.training)  # the summary goes into the model JSON
    assert model.image_classifier is not None and model.image_classifier.feature_version == IMAGE_FEATURE_VERSION
    # rows outside the image get the uniform term, as in the planner
    li = image_log_prob(model.image_classifier, data(2, 0.0)["image_features"])
    assert li[0] == LOG_HALF and np.all(li < 0)
    no_val = fit_model("katana_gripper", data(30, 0.0), names)
    assert no_val.image_weight == 1.0 and "no validation" in no_val.training["image_weight"]["source"]
    again = ranking_report(model, data(10, 0.0), fit_weight=False)
    assert again["product"]["image_weight"] == model.image_weight and "image_weight" not in again


def test_planner_scores_with_the_models_image_weight():
    from grasp_opt import GraspPlanner
    from sim.episode import Episode

    ep = Episode.start("katana_gripper", "single", 3)
    model = GraspModel.load(default_model_path("katana_gripper"))
    assert model.image_classifier is not None
    model.image_weight = 1.0  # the shipped weight may be 0 (fitted on validation): compare 1 with 0.5
    full = GraspPlanner(ep.scene.robot, model=model).score(ep.observation, seed=0, budget=30)
    model.image_weight = 0.5
    half = GraspPlanner(ep.scene.robot, model=model).score(ep.observation, seed=0, budget=30)
    assert len(full) > 0 and len(full) == len(half)
    np.testing.assert_allclose(half.log_p_image, 0.5 * full.log_p_image)
    np.testing.assert_allclose(half.log_p_cloud, full.log_p_cloud)
    np.testing.assert_allclose(half.score, full.log_p_cloud + 0.5 * full.log_p_image)


def test_an_older_image_classifier_reads_the_leading_columns_of_the_current_features():
    """A classifier of version 1 (51 features) scores rows of the current 66 from their first 51 columns, also
    where only the newer columns are missing (a shard without an image); rows missing its own columns are
    uniform."""
    from grasp_opt.score.evaluation import LOG_HALF, image_log_prob
    from grasp_opt.score.image_features import IMAGE_FEATURE_VERSIONS, image_feature_names
    from grasp_opt.score.model import LogisticModel

    rng = np.random.default_rng(0)
    names = image_feature_names(IMAGE_FEATURE_VERSIONS[0])
    clf = LogisticModel(rng.normal(size=51), 0.3, np.zeros(51), np.ones(51), names, IMAGE_FEATURE_VERSIONS[0])
    X = rng.normal(size=(6, 66))
    X[1, 60] = np.nan  # only a newer column missing
    X[2, 10] = np.nan  # one of its own missing
    out = image_log_prob(clf, X)
    expected = clf.log_prob(np.nan_to_num(X[:, :51]))
    assert np.allclose(out[[0, 1, 3, 4, 5]], expected[[0, 1, 3, 4, 5]]) and out[2] == LOG_HALF
