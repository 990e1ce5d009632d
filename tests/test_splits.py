"""The frozen splits, the provenance every result carries, and the guard on test-split runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from benchmarks._common import git_state, model_hashes, provenance
from benchmarks.splits import (
    SPLITS,
    VALIDATION_MESHES,
    VALIDATION_SEED_BASE,
    SplitProtocolError,
    check_fresh_seeds,
    check_test_run,
    split_of_classes,
    used_test_offsets,
    used_test_seeds,
    validation_dir,
    validation_scene_seeds,
    validation_shape_seeds,
)
from sim.dataset import DatasetConfig
from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES, VALIDATION_CLASSES
from sim.trial import JUDGE_VERSION


def test_the_splits_are_disjoint_and_named():
    assert set(SPLITS) == {"training", "validation", "test"}
    assert SPLITS["test"].classes == NOVEL_CLASSES
    assert not set(SPLITS["training"].classes) & set(NOVEL_CLASSES)
    assert split_of_classes(["plate", "bowl"]) == "validation" and split_of_classes(["ball"]) == "test"
    with pytest.raises(ValueError, match="mix"):
        split_of_classes(["ball", "plate"])


def test_held_out_validation_scenes_never_meet_a_dataset_seed():
    seeds = {s for c in TRAINING_CLASSES for s in validation_scene_seeds(c, 600)}
    for validation in (False, True):
        data = DatasetConfig("wam_barrett", scenes=1000, seed=9, validation=validation).scene_seeds()
        assert max(data) < VALIDATION_SEED_BASE <= min(seeds)
    with pytest.raises(ValueError, match="training class"):
        validation_scene_seeds("ball", 3)


def test_validation_shape_scenes_meet_no_other_scene_of_the_splits():
    from benchmarks.table2 import VALIDATION_SEED_BASES
    from benchmarks.table3 import VALIDATION_RACK_SEED_BASE

    assert set(VALIDATION_CLASSES) <= set(SPLITS["validation"].classes)
    assert not set(SPLITS["validation"].classes) & set(NOVEL_CLASSES)
    shapes = {s for c in VALIDATION_CLASSES for s in validation_shape_seeds(c, 600)}
    held_out = {s for c in TRAINING_CLASSES for s in validation_scene_seeds(c, 600)}
    clutter = {base + t for base in [*VALIDATION_SEED_BASES.values(), VALIDATION_RACK_SEED_BASE] for t in range(600)}
    assert not shapes & held_out and not shapes & clutter
    with pytest.raises(ValueError, match="validation shape"):
        validation_shape_seeds("helmet", 3)


def test_table1_runs_named_validation_classes_and_refuses_test_ones():
    from benchmarks.runner import SpecError
    from benchmarks.table1 import trial_plan

    trials, names = trial_plan("validation", 3, 0, classes=("upturned_bowl", "bowl"))
    assert names == ["upturned_bowl", "bowl"]
    assert [(c, s) for c, _, s in trials[:3]] == [
        ("upturned_bowl", s) for s in validation_shape_seeds("upturned_bowl", 3)
    ]
    assert [s for c, _, s in trials[3:]] == validation_scene_seeds("bowl", 3)
    with pytest.raises(SpecError, match="helmet"):
        trial_plan("validation", 3, 0, classes=("helmet",))
    with pytest.raises(SpecError, match="validation split"):
        trial_plan("test", 3, 101, classes=("upturned_bowl",))


def test_the_validation_meshes_are_where_the_split_says():
    folder = validation_dir()
    if not folder.is_dir():
        pytest.skip(f"no validation meshes at {folder} (set GRASP_OPT_VALIDATION)")
    assert sorted(p.stem for p in folder.glob("*.obj")) == sorted(m.name for m in VALIDATION_MESHES)
    assert all(0.005 < m.mass_kg < 1.2 for m in VALIDATION_MESHES)


def test_provenance_records_commit_split_seeds_models_and_judge():
    prov = provenance("validation", 7, [3, 1], "wam_barrett", None, "segmented", grip_force=8.0)
    assert prov["split"] == "validation" and prov["seed_offset"] == 7 and prov["seeds"] == [3, 1]
    assert prov["judge_version"] == JUDGE_VERSION and prov["target"] == "segmented" and prov["grip_force"] == 8.0
    ((name, digest),) = prov["models"].items()
    assert name == "wam_barrett.json" and len(digest) == 64
    assert set(git_state()) == {"commit", "dirty"}
    assert model_hashes("wam_barrett", "heuristic") == {"heuristic": None}
    with pytest.raises(ValueError, match="split"):
        provenance("tests", 0, [], "wam_barrett")


def _result(folder, name, offset, split="test", benchmark="table1", run="wam/geometric"):
    payload = {"benchmark": benchmark, "provenance": {"split": split, "seed_offset": offset, "run": run}}
    (folder / name).write_text(json.dumps(payload))


def test_a_test_run_needs_a_clean_tree_and_a_fresh_seed_offset(tmp_path, monkeypatch):
    monkeypatch.delenv("GRASP_OPT_ALLOW_TEST_RERUN", raising=False)
    monkeypatch.setattr("benchmarks.splits.RESULTS_DIR", tmp_path.resolve())
    _result(tmp_path, "table1_old.json", 3)
    _result(tmp_path, "table1_val.json", 4, split="validation")
    _result(tmp_path, "table2_other.json", 5, benchmark="table2")
    assert used_test_offsets(tmp_path, "table1") == {3: ["table1_old.json"]}
    out = tmp_path / "table1_new.json"

    def prov(offset, dirty=False, split="test", run="wam/geometric"):
        return {"split": split, "dirty": dirty, "seed_offset": offset, "run": run}

    with pytest.raises(SplitProtocolError, match="clean commit"):
        check_test_run(prov(9, dirty=True), out, "table1")
    with pytest.raises(SplitProtocolError, match="seed offset 3"):
        check_test_run(prov(3), out, "table1")
    check_test_run(prov(3, run="wam/paper"), out, "table1")  # another method on the same scenes: paired
    check_test_run(prov(4), out, "table1")  # used on validation only
    check_test_run(prov(5), out, "table1")  # another benchmark's
    check_test_run(prov(3), tmp_path / "table1_old.json", "table1")  # a resumed run
    check_test_run(prov(3, dirty=True, split="validation"), out, "table1")
    elsewhere = prov(3, dirty=True)  # a smoke run written outside the results folder is no test run
    check_test_run(elsewhere, tmp_path / "smoke" / "table1_new.json", "table1")
    assert elsewhere["reported"] is False
    monkeypatch.setenv("GRASP_OPT_ALLOW_TEST_RERUN", "1")
    prov = prov(3)
    check_test_run(prov, out, "table1")
    assert prov["rerun_allowed"] is True


def test_a_test_run_needs_scenes_no_earlier_run_of_its_configuration_ran(tmp_path, monkeypatch):
    monkeypatch.delenv("GRASP_OPT_ALLOW_TEST_RERUN", raising=False)
    monkeypatch.setattr("benchmarks.splits.RESULTS_DIR", tmp_path.resolve())
    payload = {
        "benchmark": "table3",
        "provenance": {"split": "test", "seed_offset": 5, "run": "k/g", "seeds": [15, 16]},
    }
    (tmp_path / "table3_old.json").write_text(json.dumps(payload))
    assert used_test_seeds(tmp_path, "table3") == {15, 16} and used_test_seeds(tmp_path, "table1") == set()
    out = tmp_path / "table3_new.json"

    def prov(offset, seeds, run="k/g"):
        return {"split": "test", "dirty": False, "seed_offset": offset, "run": run, "seeds": seeds}

    with pytest.raises(SplitProtocolError, match="1 of this run's scene seeds"):
        check_test_run(prov(6, [16, 17]), out, "table3")  # a fresh offset, but the next one: a shared scene
    check_test_run(prov(7, [17, 18]), out, "table3")
    check_test_run(prov(6, [16, 17], run="k/other"), out, "table3")  # another configuration: paired scenes
    with pytest.raises(SplitProtocolError, match="scene seeds"):
        check_fresh_seeds(range(10, 20), out, "table3", "k/g")  # every seed a run may draw
    monkeypatch.setenv("GRASP_OPT_ALLOW_TEST_RERUN", "1")
    check_fresh_seeds([16], out, "table3", "k/g")


def test_table1_takes_the_depth_cameras_noise_as_an_ablation(tmp_path):
    """``benchmarks.table1`` option ``depth_noise_m``: the scenes' depth camera with that range noise, recorded in
    the run's config and its log's run id (a log of the default sensor is not continued with another); a negative
    or non-finite value is refused; a noise-free camera sees the same depth whatever the noise seed."""
    from benchmarks.runner import Judge, Spec, SpecError
    from benchmarks.table1 import BENCHMARK
    from sim.episode import Episode
    from sim.sensors import DepthCameraConfig

    def prepared(noise):
        options = {} if noise == "default" else {"depth_noise_m": noise}
        out = str(tmp_path / "t.json")
        spec = Spec(
            "t", "table1", "validation", ("katana_gripper",), ("geometric",), 1, 0, Judge(), out, options=options
        )
        return BENCHMARK.prepare(spec, "katana_gripper", ("geometric",), tmp_path / "t.json")

    default, free = prepared("default"), prepared(0.0)
    assert default.state["depth_config"] is None and default.config["depth_noise_m"] is None
    assert free.state["depth_config"].noise_sigma == 0.0 and free.config["depth_noise_m"] == 0.0
    assert free.run_id == default.run_id + "/depth_noise=0"
    for bad in (-0.01, float("nan"), True, "0.02"):
        with pytest.raises(SpecError, match="depth_noise_m"):
            prepared(bad)
    cam = DepthCameraConfig(noise_sigma=0.0)
    a = Episode.start("katana_gripper", "single", 3, observe_seed=1, object_class="block", depth_config=cam)
    b = Episode.start("katana_gripper", "single", 3, observe_seed=2, object_class="block", depth_config=cam)
    noisy = Episode.start("katana_gripper", "single", 3, observe_seed=1, object_class="block")
    assert np.array_equal(a.observation.depth, b.observation.depth)
    assert not np.array_equal(a.observation.depth, noisy.observation.depth)
