"""Labelled data (harness shards, resume, class refusal) and fitting the logistic models."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt.features import FEATURE_VERSION
from grasp_opt.training import evaluate, fit_logistic
from sim.dataset import DatasetConfig, generate_dataset, load_dataset
from sim.errors import SimError


def test_dataset_refuses_test_classes_for_training():
    with pytest.raises(SimError, match="refusing"):
        DatasetConfig(robot="katana_gripper", scenes=1, classes=("ball",)).validate()
    DatasetConfig(robot="katana_gripper", scenes=1, classes=("ball",), validation=True).validate()


def test_dataset_shards_resume_and_labels(tmp_path, capsys):
    cfg = DatasetConfig(robot="katana_gripper", scenes=2, per_scene=2, workers=1, sample_attempts=40)
    out = tmp_path / "ds"
    first = generate_dataset(cfg, out)
    shards = sorted(out.glob("shard_*.npz"))
    assert len(shards) == 2 and first["trials"] >= 2
    shards[0].unlink()  # as if the run had been killed before this scene finished
    mtime = shards[1].stat().st_mtime_ns
    again = generate_dataset(cfg, out)
    assert again == first and shards[1].stat().st_mtime_ns == mtime  # only the missing scene was redone
    d = load_dataset(out)
    assert d["features"].shape[0] == d["success"].shape[0] == first["trials"]
    assert d["image_features"].shape[1] == 51 and set(d["object_class"]) <= {"plate", "bowl", "block"}
    assert "[dataset]" in capsys.readouterr().err


def test_fit_recovers_a_known_logistic_rule():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(2000, 5)) * [1, 2, 0.5, 1, 3] + [0, 1, 0, 0, 2]
    w = np.array([1.5, -1.0, 0.0, 0.5, 0.0])
    p = 1 / (1 + np.exp(-(X - [0, 1, 0, 0, 2]) @ w))
    y = rng.random(2000) < p
    model, summary = fit_logistic(X[:1500], y[:1500], [f"f{i}" for i in range(5)], FEATURE_VERSION)
    assert summary["n"] == 1500 and 0.3 < summary["positive_fraction"] < 0.7
    held = evaluate(model, X[1500:], y[1500:])
    assert held["roc_auc"] > 0.8
    # the signs of the learned weights follow the true ones (in standardised units)
    assert model.weights[0] > 0 and model.weights[1] < 0 and model.weights[3] > 0
    with pytest.raises(ValueError, match="one class"):
        fit_logistic(X, np.zeros(2000), [f"f{i}" for i in range(5)], FEATURE_VERSION)
