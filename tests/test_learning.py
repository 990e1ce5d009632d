"""Labelled data (harness shards, resume, class refusal) and fitting the logistic models."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import grasp_opt
from grasp_opt.errors import DatasetError
from grasp_opt.score.datasets import load_dataset
from grasp_opt.score.features import FEATURE_VERSION
from grasp_opt.score.training import evaluate, fit_logistic
from sim.dataset import DatasetConfig, generate_dataset
from sim.errors import SimError

MODELS = Path(grasp_opt.__file__).parent / "models"  # the shipped models, where the package is installed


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
    assert d["image_features"].shape[1] == 66 and set(d["object_class"]) <= {"plate", "bowl", "block"}
    # recomputed from the stored (reduced) image, the image features stay those the planner computed from the full one
    stored = np.concatenate([np.load(s)["image_features"] for s in shards])
    assert np.isfinite(d["image_features"]).all()
    assert np.allclose(d["image_features"], stored, rtol=0.05, atol=0.02)
    # every grasp carries the disturbance verdict (robust implies lifted and held) and how it was chosen
    assert d["robust"].dtype == bool and d["robust_known"].all() and not (d["robust"] & ~d["success"]).any()
    assert set(d["source"]) <= {"random", "explore"} and (d["source"] == "random").any()
    assert d["shards_without_robust"] == [] and int(np.load(shards[1])["shard_version"]) == 2
    shard = np.load(shards[1])  # the colour image, reduced, for image features beyond the stored ones
    assert shard["rgb"].dtype == np.uint8 and shard["rgb"].shape == (240, 320, 3) and shard["rgb"].std() > 0
    assert shard["rgb_K"].shape == (3, 3) and shard["transform_rgb_camera_to_world"].shape == (4, 4)
    assert "rgb" not in d  # a per-scene key: not concatenated with the rows
    assert "[dataset]" in capsys.readouterr().err
    assert len((out / "trials.jsonl").read_text().splitlines()) == 3  # one log row per finished scene
    # a shard written before shards stored the image gets it back from its rebuilt scene, bit for bit
    from sim.dataset_images import add_images

    rgb = shard["rgb"].copy()
    old = {k: v for k, v in dict(shard).items() if k not in ("rgb", "rgb_K", "transform_rgb_camera_to_world")}
    np.savez(shards[1], **old)
    assert add_images(out, progress=None) == {"added": 1, "had_image": 1, "empty": 0}
    assert np.array_equal(np.load(shards[1])["rgb"], rgb)
    assert add_images(out, progress=None)["added"] == 0  # a rerun has nothing left to do
    old["depth"] = old["depth"] + np.float32(0.01)  # a scene that no longer renders what was stored
    np.savez(shards[1], **old)
    with pytest.raises(SimError, match="another depth image than the stored one"):
        add_images(out, progress=None)


def test_reduced_rgb_averages_blocks_and_keeps_the_projection():
    from grasp_opt import reduced_rgb

    rgb = np.arange(5 * 7 * 3, dtype=np.uint8).reshape(5, 7, 3)  # a ragged edge: the last row and column go
    K = np.array([[500.0, 0.0, 3.0], [0.0, 480.0, 2.0], [0.0, 0.0, 1.0]])
    small, Ks = reduced_rgb(rgb, K)
    assert small.shape == (2, 3, 3) and small.dtype == np.uint8
    assert small[1, 2, 0] == round(rgb[2:4, 4:6, 0].astype(float).mean())
    point = np.array([0.01, -0.02, 0.5])  # a point in the camera frame (m)
    uv, uv_small = (K @ point)[:2] / point[2], (Ks @ point)[:2] / point[2]
    np.testing.assert_allclose(uv_small, (uv + 0.5) / 2 - 0.5)  # the same point on the reduced pixel grid
    with pytest.raises(DatasetError, match="uint8"):
        reduced_rgb(rgb.astype(float), K)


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
    folder,
    split: str,
    object_class: str = "block",
    robot_name: str = "katana_gripper",
    image_features: str = "random",
    robust: bool = False,
    seeds=range(5),
    sources=None,
    config=None,
):
    """Five scenes of a box on a table (a depth image), 16 random configurations each, labelled by a known rule
    (``success``: theta_0 above its median); ``image_features`` ``"random"`` (normal draws) or ``"nan"`` (no
    image). ``robust``: shards of the current format, with ``robust`` (a success with theta_1 above its median)
    and ``source`` (``sources``, one per row of a scene; default all ``random``); else version-1 shards, without
    them. ``config``: more of ``dataset.json``'s config."""
    import json

    import numpy as np

    from grasp_opt.score.datasets import SHARD_VERSION, write_shard
    from kinematics import load_robot

    folder.mkdir()
    (folder / "dataset.json").write_text(
        json.dumps({"config": {"robot": robot_name, **(config or {})}, "split": split})
    )
    robot = load_robot(robot_name)
    rng = np.random.default_rng(0)
    K = np.array([[150.0, 0, 88], [0, 150.0, 72], [0, 0, 1]])
    T_cam = np.array([[0, -1, 0, 0.1], [-1, 0, 0, 0], [0, 0, -1, 0.8], [0, 0, 0, 1.0]])
    depth = np.full((144, 176), 0.8)
    depth[50:90, 70:110] = 0.75
    for seed in seeds:
        theta = robot.random_theta(rng, 16)
        n = len(theta)
        success = theta[:, 0] > np.median(theta[:, 0])
        shard = {
            "features": np.zeros((n, 1)),
            "image_features": rng.normal(size=(n, 51)) if image_features == "random" else np.full((n, 51), np.nan),
            "theta": theta,
            "transform_hand_to_world": np.array([robot.hand_pose(t) for t in theta]),
            "success": success,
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
        }
        if robust:
            shard.update(
                robust=success & (theta[:, 1] > np.median(theta[:, 1])),
                source=np.array(sources or ["random"] * n),
                shard_version=np.array(SHARD_VERSION),
                judge_version=np.array(2),
            )
        write_shard(folder, seed, shard)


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
    assert after["training"]["validation_classes"] == ["block"] and after["training"]["validation_scenes"] == 5
    assert "ranking" in after["training"]["validation"]
    # a test class, or training data, never choose the weight
    assert main(["reweigh", "--model", str(model), "--validation", str(tmp_path / "novel"), "--out", str(out)]) == 2
    assert main(["reweigh", "--model", str(model), "--validation", str(tmp_path / "train"), "--out", str(out)]) == 2


def test_old_shards_load_without_robust_labels_and_training_on_robust_refuses_them(tmp_path):

    from grasp_opt.score.datasets import default_label, grasp_labels, load_datasets

    _write_box_dataset(tmp_path / "old", "training")  # version-1 shards: no robust, no source
    _write_box_dataset(tmp_path / "new", "training", robust=True, seeds=range(5, 10))
    old = load_dataset(tmp_path / "old")
    assert (
        not old["robust_known"].any() and set(old["source"]) == {"unknown"} and len(old["shards_without_robust"]) == 5
    )
    assert default_label(old) == "lift" and grasp_labels(old, "lift").sum() == old["success"].sum()
    with pytest.raises(DatasetError, match=r"80 of 80 grasps have no robust label .*--label lift"):
        grasp_labels(old, "robust")
    new = load_dataset(tmp_path / "new")
    assert default_label(new) == "robust" and np.array_equal(grasp_labels(new, "robust"), new["robust"])
    both = load_datasets([tmp_path / "old", tmp_path / "new"])  # mixed formats read together
    assert len(both["success"]) == 160 and both["robust_known"].sum() == 80 and default_label(both) == "lift"
    with pytest.raises(DatasetError, match="80 of 160 grasps have no robust label"):
        grasp_labels(both, "robust")
    _write_box_dataset(tmp_path / "val", "validation", robust=True)
    with pytest.raises(DatasetError, match="must share the robot and the split"):
        load_datasets([tmp_path / "new", tmp_path / "val"])


def test_train_label_choice_is_recorded_and_several_folders_train_as_one(tmp_path, capsys):
    import json

    from grasp_opt_cli.main import main

    _write_box_dataset(tmp_path / "a", "training", robust=True)
    _write_box_dataset(tmp_path / "b", "training", robust=True, seeds=range(5, 10))
    _write_box_dataset(tmp_path / "old", "training", seeds=range(10, 15))
    _write_box_dataset(tmp_path / "val", "validation", robust=True)
    out = tmp_path / "m.json"
    args = ["train", "--data", str(tmp_path / "a"), str(tmp_path / "b"), "--validation", str(tmp_path / "val")]
    assert main([*args, "--out", str(out)]) == 0  # auto: robust, every grasp holds it
    t = json.loads(out.read_text())["training"]
    assert t["label"] == "robust" and t["validation"]["label"] == "robust" and t["scenes"] == 10
    assert t["grasp_score"]["n"] == 160 and t["grasp_sources"] == {"random": 160}
    d = load_dataset(tmp_path / "a")
    n_robust = int(d["robust"].sum()) + int(load_dataset(tmp_path / "b")["robust"].sum())
    assert t["grasp_score"]["positives"] == n_robust < int(d["success"].sum()) * 2
    assert t["grasp_score"]["cv"] == "scene-grouped 5-fold (10 scenes)"
    assert main([*args, "--label", "lift", "--out", str(out)]) == 0
    t = json.loads(out.read_text())["training"]
    assert t["label"] == "lift" and t["label_source"].startswith("lift") and t["validation"]["label"] == "lift"
    capsys.readouterr()
    old = ["train", "--data", str(tmp_path / "a"), str(tmp_path / "old"), "--out", str(out)]
    assert main([*old, "--label", "robust"]) == 2  # robust asked for, some grasps lack it
    assert "have no robust label" in capsys.readouterr().err
    assert main(old) == 0 and json.loads(out.read_text())["training"]["label"] == "lift"  # auto falls back, says so
    assert "training on the lift label: 5 shards hold no robust label" in capsys.readouterr().err


def test_cross_validation_keeps_each_scene_in_one_fold():
    """Scene-level labels and a feature that identifies the scene: folds over grasps see every scene in both parts
    and report a near-perfect AUC; scene-grouped folds report chance, as a new scene would."""
    from grasp_opt.score.training import cv_folds

    rng = np.random.default_rng(1)
    scenes = np.repeat(np.arange(40), 10)
    X = rng.normal(size=(40, 30))[scenes] + 0.05 * rng.normal(size=(400, 30))
    y = (rng.random(40) < 0.5)[scenes]
    for tr, te in cv_folds(y, scenes, seed=0):
        assert not set(scenes[tr]) & set(scenes[te])
    names = [f"f{i}" for i in range(30)]
    _, grouped = fit_logistic(X, y, names, FEATURE_VERSION, groups=scenes)
    _, by_row = fit_logistic(X, y, names, FEATURE_VERSION)
    assert grouped["cv"] == "scene-grouped 5-fold (40 scenes)" and grouped["cv_folds_used"] == 5
    assert by_row["cv_roc_auc"] > 0.95 and grouped["cv_roc_auc"] < 0.75
    with pytest.raises(ValueError, match="scene-grouped 5-fold cross-validation needs at least 5"):
        fit_logistic(X[:60], np.arange(60) % 2 == 0, names, FEATURE_VERSION, groups=np.arange(60) % 4)


def test_both_parts_are_fitted_to_rank_the_grasps_of_a_scene():
    """A feature whose scene mean marks the hard scenes (high where a scene's grasps mostly fail) and whose value
    within a scene marks its good grasps: a pooled fit learns the scene effect and ranks each scene's grasps
    backwards; the within-scene fit (scene-centred features) ranks them right, its refitted intercept balances
    the classes on the uncentred rows (the class-weighted mean probability is 1/2, the balanced log-loss's
    optimum), and fit_model fits both parts that way."""
    from grasp_opt.score.evaluation import within_scene_auc
    from grasp_opt.score.image_features import IMAGE_FEATURE_VERSION, image_feature_names
    from grasp_opt.score.training import fit_model

    rng = np.random.default_rng(2)
    n_scenes, per = 120, 12
    scenes = np.repeat(np.arange(n_scenes), per)
    hardness = rng.normal(size=n_scenes)[scenes]
    within = rng.normal(size=len(scenes))
    y = within + 0.7 * rng.normal(size=len(scenes)) > 1.5 * hardness  # hard scenes: few successes
    names = image_feature_names()
    X = rng.normal(size=(len(scenes), len(names)))
    X[:, 0] = 3.0 * hardness + within  # the scene's hardness dominates the feature's spread
    pooled, _ = fit_logistic(X, y, names, IMAGE_FEATURE_VERSION, groups=scenes)
    ranked, summary = fit_logistic(X, y, names, IMAGE_FEATURE_VERSION, groups=scenes, within_scene=True)
    assert within_scene_auc(pooled.log_prob(X), y, scenes).within_scene < 0.45
    assert within_scene_auc(ranked.log_prob(X), y, scenes).within_scene > 0.85
    assert summary["objective"].startswith("within-scene") and summary["cv_within_scene_auc"] > 0.8
    p = ranked.prob(X)
    assert 0.5 * p[y].mean() + 0.5 * p[~y].mean() == pytest.approx(0.5, abs=1e-4)
    with pytest.raises(ValueError, match="scene seeds"):
        fit_logistic(X, y, names, IMAGE_FEATURE_VERSION, within_scene=True)
    data = {"features": X[:, 1:4], "image_features": X, "success": y, "scene_seed": scenes}
    model = fit_model("katana_gripper", data, ["a", "b", "c"])
    assert model.training["image_classifier"]["objective"].startswith("within-scene")
    assert model.training["grasp_score"]["objective"].startswith("within-scene")
    assert within_scene_auc(model.image_classifier.log_prob(X), y, scenes).within_scene > 0.85
    no_scenes = fit_model("katana_gripper", {k: v for k, v in data.items() if k != "scene_seed"}, ["a", "b", "c"])
    assert "objective" not in no_scenes.training["grasp_score"]  # no scenes to centre on: the pooled fit


def test_planner_round_labels_the_scores_top_rows_and_refinements_and_resumes(tmp_path, capsys):
    from grasp_opt import PlannerConfig
    from sim.episode import Episode

    model = str(MODELS / "wam_barrett.json")
    cfg = DatasetConfig(
        robot="wam_barrett",
        scenes=1,
        workers=1,
        source="planner",
        model=model,
        top_k=2,
        explore_per_success=1,
        explore_successes=1,
    )
    out = tmp_path / "round1"
    first = generate_dataset(cfg, out)
    (shard,) = sorted(out.glob("shard_*.npz"))
    d = dict(np.load(shard))
    src = list(d["source"])
    assert src.count("score_top") == 2 and "refined" in src and set(src) <= {"score_top", "refined", "explore"}
    assert src == sorted(src, key=["score_top", "refined", "explore"].index)  # the top rows first, then the refined
    assert not (d["robust"] & ~d["success"]).any() and int(d["shard_version"]) == 2
    # the score_top rows are the model's best-scored rows, best first (those with a path)
    ep = Episode.start("wam_barrett", "single", seed=0, object_class=str(d["object_class"][0]), observe_seed=0)
    scored = ep.score(
        seed=0,
        budget=cfg.sample_attempts,
        method="paper",
        config=PlannerConfig(n_candidates=cfg.n_candidates),
        model=model,
    )
    ranked = [scored.theta[i] for i in scored.order()[:8]]
    top = d["theta"][d["source"] == "score_top"]
    picks = [next(r for r, th in enumerate(ranked) if np.allclose(th, t)) for t in top]
    assert picks == sorted(picks)
    refined = d["theta"][d["source"] == "refined"]  # moved rows, none of them a row of the scored set
    assert not any(np.allclose(th, t) for th in scored.theta for t in refined)
    # a better row was passed over only for want of a path (the path seed plan() gives its rank)
    assert all(ep.plan_path(scored, ranked[r], seed=r) is None for r in range(picks[-1]) if r not in picks)
    assert json.loads((out / "dataset.json").read_text())["model_sha256"]
    # resume: nothing left to do; another source or model into the same folder is refused
    capsys.readouterr()
    assert generate_dataset(cfg, out) == first and "0 of 1 scenes to label" in capsys.readouterr().err
    with pytest.raises(SimError, match="each round's labels .* go into their own folder"):
        generate_dataset(DatasetConfig(robot="wam_barrett", scenes=1, workers=1), out)


def test_a_kitchen_round_labels_the_rules_rows_in_clutter_of_training_classes(tmp_path):
    """``kind="clutter_kitchen"``, ``method="geometric"``: the scene is the kitchen of its seed with training-class
    neighbours only, its target a plate or a bowl; the top rows are the rule's first rows with a path, in its order;
    the folder refuses another kind or method."""
    from sim.dataset import scene_episode

    model = str(MODELS / "wam_barrett.json")
    cfg = DatasetConfig(
        robot="wam_barrett",
        scenes=1,
        seed=3,
        workers=1,
        source="planner",
        model=model,
        top_k=2,
        explore_per_success=0,
        kind="clutter_kitchen",
        method="geometric",
    )
    out = tmp_path / "kitchen"
    generate_dataset(cfg, out)
    (shard,) = sorted(out.glob("shard_*.npz"))
    d = dict(np.load(shard))
    assert int(d["scene_seed"][0]) == 300_000 and str(d["object_class"][0]) in ("plate", "bowl")
    src = list(d["source"])
    assert src.count("score_top") == 2 and set(src) <= {"score_top", "refined"}
    ep, cls, _ = scene_episode("wam_barrett", 3, cfg.classes, 300_000, "clutter_kitchen")
    assert cls == str(d["object_class"][0])
    assert {o.spec.object_class for o in ep.scene.objects} <= {"plate", "bowl", "block"}
    scored = ep.score(seed=300_000, method="geometric", model=model)
    ranked = [scored.theta[i] for i in scored.order()]
    top = d["theta"][d["source"] == "score_top"]
    picks = [next(r for r, th in enumerate(ranked) if np.allclose(th, t)) for t in top]
    assert picks == sorted(picks)
    single = DatasetConfig(robot="wam_barrett", scenes=1, seed=3, workers=1, source="planner", model=model)
    with pytest.raises(SimError, match="holds clutter_kitchen scenes of the geometric method's rows"):
        generate_dataset(single, out)


def test_clutter_dataset_refusals():
    model = str(MODELS / "wam_barrett.json")
    kw = dict(robot="wam_barrett", scenes=1, source="planner", model=model, kind="clutter_kitchen")
    with pytest.raises(SimError, match="Table 2's test scenes"):
        DatasetConfig(**{**kw, "scenes": 60_001}).validate()
    with pytest.raises(SimError, match="labels the planner's choices: add --source planner"):
        DatasetConfig(robot="wam_barrett", scenes=1, kind="clutter_kitchen").validate()
    with pytest.raises(SimError, match="kind must be one of"):
        DatasetConfig(**{**kw, "kind": "dishwasher"}).validate()
    with pytest.raises(SimError, match="method must be one of"):
        DatasetConfig(**{**kw, "method": "oracle"}).validate()
    with pytest.raises(SimError, match="chooses the rows of --source planner"):
        DatasetConfig(robot="wam_barrett", scenes=1, method="geometric").validate()


def test_planner_round_refusals(tmp_path):
    shipped = str(MODELS / "katana_gripper.json")
    with pytest.raises(SimError, match="--source planner labels a model's choices: give the model"):
        DatasetConfig(robot="katana_gripper", scenes=1, source="planner").validate()
    with pytest.raises(SimError, match="a model is for --source planner"):
        DatasetConfig(robot="katana_gripper", scenes=1, model=shipped).validate()
    with pytest.raises(SimError, match="is katana_gripper's, the dataset is for wam_barrett"):
        DatasetConfig(robot="wam_barrett", scenes=1, source="planner", model=shipped).validate()
    with pytest.raises(SimError, match="not found"):
        DatasetConfig(robot="katana_gripper", scenes=1, source="planner", model=str(tmp_path / "no.json")).validate()
    with pytest.raises(SimError, match="source must be one of random, planner"):
        DatasetConfig(robot="katana_gripper", scenes=1, source="oracle").validate()
    with pytest.raises(SimError, match="seed must lie in 0..9"):
        DatasetConfig(robot="katana_gripper", scenes=1, seed=10).validate()


def test_learning_curve_reads_several_folders_and_fits_the_chosen_label(tmp_path):
    from benchmarks.learning_curve import main as learning_curve

    _write_box_dataset(tmp_path / "a", "training", robust=True)
    _write_box_dataset(tmp_path / "b", "training", robust=True, seeds=range(5, 10))
    _write_box_dataset(tmp_path / "val", "validation", robust=True, seeds=range(20, 25))
    out = tmp_path / "curve.json"
    argv = ["--data", str(tmp_path / "a"), str(tmp_path / "b"), "--validation", str(tmp_path / "val")]
    assert learning_curve([*argv, "--fractions", "0.5,1.0", "--repeats", "1", "--out", str(out)]) == 0
    payload = json.loads(out.read_text())
    assert payload["label"] == "robust" and payload["training_scenes"] == 10 and payload["training_grasps"] == 160
    assert [p["scenes"] for p in payload["points"]] == [5, 10]  # whole scenes, at least the 5 grouped folds need
    assert payload["points"][1]["positives"] == int(load_dataset(tmp_path / "a")["robust"].sum()) + int(
        load_dataset(tmp_path / "b")["robust"].sum()
    )


def test_planner_rounds_reads_the_first_choice_of_each_scene(tmp_path):
    from benchmarks.planner_rounds import main as planner_rounds

    sources = ["score_top", "score_top", "refined", "refined"] + ["explore"] * 12
    folder = tmp_path / "val_round1"
    cfg = {"source": "planner", "model": "m.json"}
    _write_box_dataset(folder, "validation", robust=True, sources=sources, config=cfg)
    d = load_dataset(folder, recompute_features=False)
    out = tmp_path / "rounds.json"
    assert planner_rounds(["--data", str(folder), "--out", str(out)]) == 0
    (r,) = json.loads(out.read_text())["rounds"]
    first = np.arange(5) * 16  # each scene's first row is its first score_top row
    assert r["scenes"] == 5 and r["first_choice"]["robust"]["n"] == 5
    assert r["first_choice"]["robust"]["count"] == int(d["robust"][first].sum())
    assert r["refined_choice"]["lift"]["count"] == int(d["success"][first + 2].sum())
    assert r["every_score_top"]["lift"]["n"] == 10
    _write_box_dataset(tmp_path / "random", "validation", robust=True)
    with pytest.raises(SystemExit):  # random labels hold no planner choice
        planner_rounds(["--data", str(tmp_path / "random"), "--out", str(out)])


def test_a_folder_takes_one_labelling_run_at_a_time(tmp_path):
    """A live run's lock refuses a second run into its folder; a dead run's lock is taken over, and released."""
    import os
    import socket

    from sim.dataset import LOCK_NAME

    out = tmp_path / "data"
    out.mkdir()
    lock = out / LOCK_NAME
    cfg = DatasetConfig(robot="wam_barrett", scenes=1, per_scene=1, explore_per_success=0, workers=1)
    lock.write_text(f"{socket.gethostname()} {os.getppid()}")  # a live process: this test's parent
    with pytest.raises(SimError, match=r"is being labelled .*: process \d+ on .* holds the lock"):
        generate_dataset(cfg, out)
    assert not list(out.glob("shard_*.npz"))
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    lock.write_text(f"{socket.gethostname()} {dead.stdout.strip()}")  # that process has exited
    assert generate_dataset(cfg, out)["scenes"] == 1
    assert not lock.exists()
