"""Labelled data (harness shards, resume, class refusal) and fitting the logistic models."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from grasp_opt.score.datasets import load_dataset
from grasp_opt.score.features import FEATURE_VERSION
from grasp_opt.score.training import evaluate, fit_logistic
from sim.dataset import DatasetConfig, generate_dataset
from sim.errors import SimError


def test_dataset_refuses_test_classes_for_training_and_for_validation():
    for validation in (False, True):
        with pytest.raises(SimError, match="test split"):
            DatasetConfig(robot="katana_gripper", scenes=1, classes=("ball",), validation=validation).validate()
    DatasetConfig(robot="katana_gripper", scenes=1, validation=True).validate()


def test_dataset_shards_resume_and_labels(tmp_path, capsys):
    cfg = DatasetConfig(robot="wam_barrett", scenes=2, per_scene=2, workers=1, sample_attempts=40)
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
    assert len((out / "trials.jsonl").read_text().splitlines()) == 3  # one log row per finished scene


TRAIN_WITHOUT_MUJOCO = """
import sys
sys.modules["mujoco"] = None  # any import of mujoco (or of sim, which needs it) now fails
from grasp_opt_cli.main import main
code = main(["train", "--data", sys.argv[1], "--out", sys.argv[2]])
assert "sim" not in sys.modules, "training imported the simulator"
sys.exit(code)
"""


def test_train_needs_no_simulator(tmp_path):
    import json

    # a dataset of two scenes with a depth image of a box on a table, labels from a known rule
    _write_box_dataset(tmp_path / "ds", "training", image_features="nan")
    out = tmp_path / "model.json"
    done = subprocess.run(
        [sys.executable, "-c", TRAIN_WITHOUT_MUJOCO, str(tmp_path / "ds"), str(out)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(out.read_text())["training"]["grasp_score"]["n"] == 80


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


def _write_box_dataset(
    folder, split: str, object_class: str = "block", robot_name: str = "katana_gripper", image_features: str = "random"
):
    """Two scenes of a box on a table (a depth image), 40 random configurations each, labelled by a known rule;
    ``image_features`` ``"random"`` (normal draws) or ``"nan"`` (no image)."""
    import json

    import numpy as np

    from grasp_opt.score.datasets import write_shard
    from kinematics import load_robot

    folder.mkdir()
    (folder / "dataset.json").write_text(json.dumps({"config": {"robot": robot_name}, "split": split}))
    robot = load_robot(robot_name)
    rng = np.random.default_rng(0)
    K = np.array([[150.0, 0, 88], [0, 150.0, 72], [0, 0, 1]])
    T_cam = np.array([[0, -1, 0, 0.1], [-1, 0, 0, 0], [0, 0, -1, 0.8], [0, 0, 0, 1.0]])
    depth = np.full((144, 176), 0.8)
    depth[50:90, 70:110] = 0.75
    for seed in (0, 1):
        theta = robot.random_theta(rng, 40)
        n = len(theta)
        write_shard(
            folder,
            seed,
            {
                "features": np.zeros((n, 1)),
                "image_features": rng.normal(size=(n, 51)),
                "theta": theta,
                "transform_hand_to_world": np.array([robot.hand_pose(t) for t in theta]),
                "success": theta[:, 0] > np.median(theta[:, 0]),
                "strict": np.zeros(n, bool),
                "lift": np.zeros(n),
                "reason": np.array([""] * n),
                "arm_success": np.full(n, np.nan),
                "object_class": np.array([object_class] * n),
                "size_class": np.array(["small"] * n),
                "scene_seed": np.full(n, seed),
                "feasible": np.array(n),
                "depth": depth,
                "K": K,
                "transform_camera_to_world": T_cam,
                "transform_base_to_world": np.eye(4),
            },
        )


def test_reweigh_chooses_the_image_weight_on_held_out_scenes_only(tmp_path):
    import json

    from grasp_opt_cli.main import main

    _write_box_dataset(tmp_path / "train", "training")
    _write_box_dataset(tmp_path / "val", "validation")
    _write_box_dataset(tmp_path / "novel", "validation", object_class="ball")
    model = tmp_path / "model.json"
    assert main(["train", "--data", str(tmp_path / "train"), "--out", str(model)]) == 0
    before = json.loads(model.read_text())
    assert before["training"]["image_weight"]["source"].startswith("default")
    out = tmp_path / "reweighed.json"
    assert main(["reweigh", "--model", str(model), "--validation", str(tmp_path / "val"), "--out", str(out)]) == 0
    after = json.loads(out.read_text())
    assert after["grasp_score"] == before["grasp_score"]  # the score's weights are kept
    assert after["training"]["image_weight"]["source"] == "validation: max within-scene AUC"
    assert after["image_weight"] == after["training"]["image_weight"]["weight"]
    assert after["training"]["validation_classes"] == ["block"] and after["training"]["validation_scenes"] == 2
    assert "ranking" in after["training"]["validation"]
    # a test class, or training data, never choose the weight
    assert main(["reweigh", "--model", str(model), "--validation", str(tmp_path / "novel"), "--out", str(out)]) == 2
    assert main(["reweigh", "--model", str(model), "--validation", str(tmp_path / "train"), "--out", str(out)]) == 2
