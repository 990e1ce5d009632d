"""The heuristic score (a robot without a trained model) and the training data checks."""

from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pytest

from grasp_opt import GraspModel, GraspPlanner, NoTrainedModelWarning, TrainingDataError, heuristic_model
from grasp_opt.score.features import FEATURE_VERSION, feature_names
from grasp_opt.score.heuristic import HEURISTIC_TERMS
from grasp_opt.score.training import fit_logistic, fit_model


@pytest.mark.parametrize("n", [1, 2, 3])
def test_prior_weights_are_the_stated_ones(n):
    m = heuristic_model(n)
    s = m.grasp_score
    assert s.feature_names == feature_names(n) and s.feature_version == FEATURE_VERSION
    assert m.image_classifier is None and m.is_heuristic
    w = dict(zip(s.feature_names, s.weights, strict=True))
    for term in HEURISTIC_TERMS:  # every stated term names existing columns and carries its weight
        cols = [term.feature.format(j=j) for j in range(1, n + 1)] if term.per_finger else [term.feature]
        for c in cols:
            assert w[c] == pytest.approx(term.weight / (n if term.per_finger else 1)), c
        assert term.why
    assert w["enclosed"] > 0 and w["sym_enclosed"] < 0 and w["nearest_m"] < 0 and w["pca3_s3_f1"] > 0
    assert sum(1 for v in w.values() if v != 0) == sum(n if t.per_finger else 1 for t in HEURISTIC_TERMS)


def test_prior_ranks_an_enclosing_balanced_grasp_above_an_empty_one():
    s = heuristic_model(1).grasp_score
    names = s.feature_names
    good = dict.fromkeys(names, 0.0)
    good.update(enclosed=np.log1p(40), sphere_r2cm=np.log1p(10), nearest_m=0.003, sym_enclosed=0.05, pca3_s3_f1=0.95)
    empty = dict.fromkeys(names, 0.0)
    empty.update(nearest_m=0.06, sym_near=1.0, sym_outside=1.0, sym_enclosed=1.0, sym_empty=1.0, pca3_degenerate=1.0)
    X = np.array([[good[n] for n in names], [empty[n] for n in names]])
    lp = s.log_prob(X)
    assert lp[0] > lp[1] + 5


def test_prior_saves_and_loads_as_a_model_file(tmp_path, katana):
    m = heuristic_model(katana)
    assert m.robot == "katana_gripper"
    back = GraspModel.load(m.save(tmp_path / "heuristic.json"))
    assert back.is_heuristic
    np.testing.assert_array_equal(back.grasp_score.weights, m.grasp_score.weights)


def test_prior_refuses_a_non_robot():
    with pytest.raises(TypeError, match="Robot or a number"):
        heuristic_model("katana_gripper")
    with pytest.raises(ValueError, match="at least one"):
        heuristic_model(0)


@pytest.fixture(scope="module")
def user_robot(tmp_path_factory):
    """katana_gripper copied to a folder of the user's, under another name: no shipped model."""
    import robots
    from kinematics import load_robot

    folder = tmp_path_factory.mktemp("robots") / "my_gripper"
    shutil.copytree(robots.robot_folder("katana_gripper"), folder)
    meta = json.loads((folder / "hand.json").read_text())
    meta["name"] = "my_gripper"
    (folder / "hand.json").write_text(json.dumps(meta))
    return load_robot(folder)


def test_a_robot_without_a_model_plans_with_the_prior_and_warns(user_robot, recorded):
    assert user_robot.name == "my_gripper"
    katana, obs, _ = recorded("katana_single_block_2")  # the Katana's block: the copy stands where the Katana did
    robot = user_robot.placed(katana.transform_base_to_world)
    with pytest.warns(NoTrainedModelWarning, match=r"'my_gripper'.*heuristic score.*grasp-opt train"):
        planner = GraspPlanner(robot)
    assert planner.model.is_heuristic
    res = planner.plan(obs, seed=5)
    assert res.ok, res.reason
    target = obs.points[obs.point_mask]
    assert np.min(np.linalg.norm(target - res.transform_hand_to_world[:3, 3], axis=1)) < 0.04
    with warnings.catch_warnings():  # asked for by name: no warning
        warnings.simplefilter("error")
        assert GraspPlanner(robot, model="heuristic").model.is_heuristic


def test_a_built_in_robot_keeps_its_shipped_model_without_warning(katana):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not GraspPlanner(katana).model.is_heuristic


def _data(n, positives, dim=31, seed=0):
    rng = np.random.default_rng(seed)
    y = np.zeros(n, bool)
    y[rng.choice(n, positives, replace=False)] = True
    X = rng.normal(size=(n, dim)) + y[:, None] * 0.5
    return X, y


@pytest.mark.parametrize(
    ("n", "pos", "match"),
    [
        (30, 15, r"too little data.*30 grasps, 15 successes and 15 failures.*at least 50"),
        (200, 6, r"200 grasps, 6 successes and 194 failures.*10 of each class.*few successes"),
        (200, 0, r"one class only.*0 successes"),
    ],
)
def test_training_refuses_too_little_or_unbalanced_data(n, pos, match):
    X, y = _data(n, pos)
    with pytest.raises(TrainingDataError, match=match):
        fit_logistic(X, y, [f"f{i}" for i in range(X.shape[1])], FEATURE_VERSION)


def test_training_on_small_data_warns_once_at_most(recwarn):
    X, y = _data(60, 12)
    model, summary = fit_logistic(X, y, [f"f{i}" for i in range(X.shape[1])], FEATURE_VERSION)
    assert summary["n"] == 60 and "sklearn_warnings" in summary
    assert len(recwarn) <= 1  # at most one summarising warning, never a flood


def test_fit_model_skips_an_image_classifier_it_cannot_fit():
    names = feature_names(1)
    X, y = _data(80, 20, dim=len(names))
    img = np.full((80, 4), np.nan)
    img[:30] = 0.0  # only 30 grasps with image features
    model = fit_model("katana_gripper", {"features": X, "success": y, "image_features": img}, names)
    assert model.image_classifier is None
    assert "30 grasps" in model.training["image_classifier"]["skipped"]
