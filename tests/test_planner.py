"""The planner on recorded observations: its other methods, its errors and refusals, and the model files (the
plans themselves are checked in tests/test_recorded.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from grasp_opt import GraspPlanner, GraspResult, ModelFileError, Observation, PlannerInputError
from grasp_opt.score.features import FEATURE_VERSION, feature_names
from grasp_opt.score.model import GraspModel, LogisticModel, default_model_path
from robots import robot_names


@pytest.fixture(params=["wam_clutter_kitchen_2", "katana_single_block_2"])
def planned(request, recorded_plan):
    """A recorded observation of each robot (the WAM's clutter; the Katana's workspace is small: one object inside
    it) and its planner's plan (tests/test_recorded.py checks the plan)."""
    return recorded_plan(request.param, "paper", 5)


def test_image_only_baseline_runs(planned):
    robot, obs, planner, res = planned
    base = planner.plan(obs, seed=5, method="image_only")
    assert isinstance(base, GraspResult) and base.method == "image_only"
    assert base.ok or base.reason


def test_no_feasible_candidate_is_a_result_not_an_exception(planned):
    robot, obs, planner, res = planned
    far = Observation.from_points(obs.points + [4.0, 4.0, 0.0])  # the table and its objects, 5.7 m away
    out = planner.plan(far, seed=0, budget=30)
    assert out.status == "no_grasp" and "unreachable" in out.reason


def test_bad_inputs(planned):
    robot, obs, planner, res = planned
    with pytest.raises(PlannerInputError, match="Observation"):
        planner.plan(obs.points)
    with pytest.raises(PlannerInputError, match="budget"):
        planner.plan(obs, budget=0)
    with pytest.raises(PlannerInputError, match="method"):
        planner.plan(obs, method="magic")
    with pytest.raises(PlannerInputError, match="seed"):
        planner.plan(obs, seed=1.5)


def _toy_model(n_dirs: int, version: str = FEATURE_VERSION) -> GraspModel:
    names = feature_names(n_dirs)
    f = len(names)
    score = LogisticModel(np.linspace(-1, 1, f), 0.1, np.zeros(f), np.ones(f), names, version)
    return GraspModel("toy", score, None, {"note": "made by hand for a test"})


def test_model_json_round_trip_and_version_check(tmp_path):
    m = _toy_model(2)
    path = m.save(tmp_path / "m.json")
    back = GraspModel.load(path)
    X = np.random.default_rng(0).normal(size=(5, len(back.grasp_score.feature_names)))
    np.testing.assert_allclose(back.grasp_score.log_prob(X), m.grasp_score.log_prob(X))
    raw = json.loads(path.read_text())
    raw["grasp_score"]["feature_version"] = "saxena2008-v0"
    path.write_text(json.dumps(raw))
    with pytest.raises(ModelFileError, match="retrain"):
        GraspModel.load(path)
    path.write_text("{")
    with pytest.raises(ModelFileError, match="not valid JSON"):
        GraspModel.load(path)


def test_a_model_for_another_hand_is_refused(wam):
    with pytest.raises(ModelFileError, match="another hand"):
        GraspPlanner(wam, model=_toy_model(1))


def test_shipped_models_exist_and_were_trained_on_training_classes_only():
    training = {"plate", "bowl", "block"}
    for name in robot_names():
        m = GraspModel.load(default_model_path(name))
        assert m.robot == name
        assert set(m.training["classes"]) <= training
        # validation data choose the image weight: held-out training-class scenes; a model from before the splits
        # validated on novel classes is shipped only where the weight it chose there is 0 (it moves no score)
        assert set(m.training["validation_classes"]) <= training or m.image_weight == 0.0
        assert m.image_classifier is not None
    assert set(GraspModel.load(default_model_path("katana_gripper")).training["validation_classes"]) <= training


def test_an_empty_target_mask_gives_no_grasp(planned):
    robot, obs, planner, res = planned
    import dataclasses

    blind = dataclasses.replace(obs, mask=np.zeros_like(obs.mask))
    out = planner.plan(blind, seed=0, budget=20)
    assert out.status == "no_grasp" and "mask selects no 3-D point" in out.reason
