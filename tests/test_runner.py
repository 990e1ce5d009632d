"""benchmarks.runner: a tiny spec run end to end (real planner, real harness; validation split, into tmp_path),
interrupted by its unit limit and resumed without redoing a trial, with its provenance and its pre-registered
comparison; the test-split guard refusing before any trial; the sign test."""

from __future__ import annotations

import io
import json

import pytest

from benchmarks.runner import Comparison, Spec, SpecError, run_spec, sign_test_p
from benchmarks.splits import SplitProtocolError, check_log_commits, trial_commits, validation_dir

pytestmark = pytest.mark.skipif(not validation_dir().is_dir(), reason="no validation meshes (GRASP_OPT_VALIDATION)")


def tiny(tmp_path, **kw) -> Spec:
    args = dict(
        name="tiny",
        benchmark="table1",
        split="validation",
        robots=("wam_barrett",),
        methods=("geometric", "paper"),
        trials_per_unit=1,
        out=str(tmp_path / "t1_{robot}_{method}.json"),
        comparison=Comparison("Does geometric lift more than paper here?", ("geometric", "paper")),
    )
    return Spec(**{**args, **kw})


def test_a_spec_runs_stops_at_its_limit_and_resumes_without_redoing_a_trial(tmp_path):
    spec = tiny(tmp_path, options={"budget": 60})  # a small sampling budget: six trials of the real harness
    err = io.StringIO()
    first = run_spec(spec, limit=1, stream=err)
    assert [(r.methods, r.new_units, r.complete) for r in first] == [(("geometric",), 1, False), (("paper",), 1, False)]
    assert err.getvalue().count("[table1] ") == 2  # one progress line per trial
    geo = tmp_path / "t1_wam_barrett_geometric.json"
    log = geo.with_suffix(".trials.jsonl")
    before = log.read_text().splitlines()
    assert len(before) == 1

    err = io.StringIO()
    again = run_spec(spec, limit=2, stream=err)  # resumed: the logged trials are not redone
    assert [r.new_units for r in again] == [2, 2]
    after = log.read_text().splitlines()
    assert after[:1] == before  # the first row untouched (its wall times too: not rerun)
    assert len(after) == 3 and err.getvalue().count("[table1] ") == 4

    payload = json.loads(geo.read_text())
    rows = payload["trials"]
    assert [(r["class"], r["seed"]) for r in rows] == [("plate", 2_000_000), ("bowl", 2_001_000), ("block", 2_002_000)]
    assert payload["complete"] is False and payload["overall"]["trials"] == 3
    prov = payload["provenance"]
    for field in ("commit", "dirty", "split", "seed_offset", "seeds", "models", "judge_version", "target", "run"):
        assert field in prov, field
    assert prov["split"] == "validation" and prov["seed_offset"] == 0 and prov["target"] == "segmented"
    assert prov["seeds"][:3] == [r["seed"] for r in rows] and len(prov["seeds"]) == 3 + 16  # the whole plan
    assert prov["run"] == "wam_barrett/geometric/segmented/model=None/budget=60/grip=None"
    assert prov["spec"] == "tiny" and payload["spec"]["methods"] == ["geometric", "paper"]
    assert payload["versions"]["mujoco"] and payload["machine"]["cpu_count"]

    comp = payload["comparison"]  # the same record in both arms' results, on the three paired scenes
    assert comp == json.loads((tmp_path / "t1_wam_barrett_paper.json").read_text())["comparison"]
    assert comp["pairs"] == 3 and comp["arms"] == ["geometric", "paper"] and comp["complete"] is False
    assert comp["a_only"] + comp["b_only"] + comp["both"] + comp["neither"] == 3
    assert comp["rate"]["geometric"] == payload["overall"]["success_rate"]
    assert comp["p_value"] == sign_test_p(comp["a_only"], comp["b_only"])


def test_a_refused_test_run_runs_no_trial(tmp_path, monkeypatch):
    monkeypatch.delenv("GRASP_OPT_ALLOW_TEST_RERUN", raising=False)
    monkeypatch.setattr("benchmarks.splits.RESULTS_DIR", tmp_path.resolve())
    run = "wam_barrett/geometric/segmented/model=None/budget=None/grip=None"
    earlier = {"benchmark": "table1", "provenance": {"split": "test", "seed_offset": 7, "run": run}}
    (tmp_path / "table1_earlier.json").write_text(json.dumps(earlier))
    spec = tiny(tmp_path, split="test", methods=("geometric",), comparison=None, seed_offset=7)
    with pytest.raises(SplitProtocolError, match="clean commit|seed offset 7"):
        run_spec(spec)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table1_earlier.json"]  # nothing ran, nothing written


def test_a_spec_that_cannot_run_is_refused_before_it_starts(tmp_path):
    with pytest.raises(SpecError, match="takes no options"):
        run_spec(tiny(tmp_path, options={"budgte": 5}))
    with pytest.raises(SpecError, match="unknown grasp method"):
        run_spec(tiny(tmp_path, methods=("nope",), comparison=None))
    with pytest.raises(SpecError, match="arms"):
        tiny(tmp_path, methods=("geometric",))
    assert not list(tmp_path.iterdir())


def test_an_output_takes_one_run_at_a_time(tmp_path):
    """A live run's lock on an output refuses a second run before its first trial; a dead run's lock is taken
    over, and released when the run ends."""
    import os
    import socket
    import subprocess
    import sys

    spec = tiny(tmp_path, methods=("geometric",), comparison=None)
    out = tmp_path / "t1_wam_barrett_geometric.json"
    lock = out.with_suffix(".lock")
    lock.write_text(f"{socket.gethostname()} {os.getppid()}")  # a live process: this test's parent
    with pytest.raises(SpecError, match=r"is being run .*: process \d+ on .* holds the lock"):
        run_spec(spec, limit=1, stream=io.StringIO())
    assert sorted(p.name for p in tmp_path.iterdir()) == [lock.name]  # nothing ran, nothing written
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    lock.write_text(f"{socket.gethostname()} {dead.stdout.strip()}")  # that process has exited
    (result,) = run_spec(spec, limit=0, stream=io.StringIO())
    assert result.new_units == 0 and out.is_file() and not lock.exists()


def test_the_sign_test_is_the_exact_binomial_tail():
    assert sign_test_p(0, 0) == 1.0
    assert sign_test_p(3, 3) == 1.0
    assert sign_test_p(0, 5) == pytest.approx(2 / 32)
    assert sign_test_p(6, 0) == pytest.approx(2 / 64)
    assert sign_test_p(1, 9) == pytest.approx(2 * 11 / 1024)


def test_table3_validation_racks_are_their_own_seeds_of_plates_and_bowls(tmp_path):
    from benchmarks.table3 import BENCHMARK, SEED_BASE, VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE

    def spec(split: str) -> Spec:
        return Spec("t3", "table3", split, ("katana_gripper",), ("geometric",), 2, 5, out=str(tmp_path / "t3.json"))

    run = BENCHMARK.prepare(spec("validation"), "katana_gripper", ("geometric",), tmp_path / "t3.json")
    assert run.state["rack_seeds"] == [VALIDATION_RACK_SEED_BASE + 5, VALIDATION_RACK_SEED_BASE + 6]
    assert run.state["kinds"] == VALIDATION_KINDS == ("plate", "bowl")
    test = BENCHMARK.prepare(spec("test"), "katana_gripper", ("geometric",), tmp_path / "t3.json")
    assert test.state["rack_seeds"] == [SEED_BASE + 5, SEED_BASE + 6] and test.state["kinds"] is None
    with pytest.raises(SpecError):
        BENCHMARK.prepare(spec("user"), "katana_gripper", ("geometric",), tmp_path / "t3.json")


def test_table2_validation_scenes_are_their_own_seeds_with_training_class_targets_and_neighbours(tmp_path):
    from benchmarks.table2 import (
        BENCHMARK,
        SEED_BASE,
        VALIDATION_KITCHEN_SEED_BASE,
        VALIDATION_POOL,
        VALIDATION_TERRAIN_SEED_BASE,
    )
    from sim.trial_log import TrialLog

    def spec(split: str, **options) -> Spec:
        out = str(tmp_path / "t2.json")
        return Spec("t2", "table2", split, ("wam_barrett",), ("geometric",), 1, 3, out=out, options=options)

    run = BENCHMARK.prepare(spec("validation"), "wam_barrett", ("geometric",), tmp_path / "t2.json")
    assert run.state["kinds"] == ["clutter_kitchen"] and run.config["pool"] == list(VALIDATION_POOL)
    log = TrialLog(tmp_path / "t2.trials.jsonl", BENCHMARK.key_fields)
    assert next(iter(BENCHMARK.units(run, log))) == ("clutter_kitchen", VALIDATION_KITCHEN_SEED_BASE + 3)
    test = BENCHMARK.prepare(spec("test"), "wam_barrett", ("geometric",), tmp_path / "t2.json")
    assert next(iter(BENCHMARK.units(test, log))) == ("clutter_terrain", SEED_BASE["clutter_terrain"] + 3)
    assert run.run_id != test.run_id
    terrain = BENCHMARK.prepare(spec("validation", kinds=("clutter_terrain",)), "wam_barrett", ("geometric",), tmp_path)
    assert next(iter(BENCHMARK.units(terrain, log))) == ("clutter_terrain", VALIDATION_TERRAIN_SEED_BASE + 3)
    assert terrain.config["targets"] == {"clutter_terrain": ["block", "bowl"]}  # training classes, not tubes and rocks
    with pytest.raises(SpecError, match="kinds"):
        BENCHMARK.prepare(spec("validation", kinds=("clutter_moon",)), "wam_barrett", ("geometric",), tmp_path)


def test_a_run_continued_at_another_commit_counts_each_commits_trials(tmp_path, monkeypatch):
    spec = tiny(tmp_path, methods=("geometric",), comparison=None, trials_per_unit=2, options={"classes": ["block"]})
    for commit in ("a" * 40, "b" * 40):  # the first trial at one commit, the second at another
        monkeypatch.setattr("benchmarks._common._STARTED", {"commit": commit, "dirty": False})
        err = io.StringIO()
        run_spec(spec, limit=1, stream=err)
    assert "continuing a log with trials run at commit aaaaaaaa; this run is at bbbbbbbb" in err.getvalue()
    out = tmp_path / "t1_wam_barrett_geometric.json"
    rows = [json.loads(line) for line in out.with_suffix(".trials.jsonl").read_text().splitlines()]
    assert [r["commit"] for r in rows] == ["a" * 40, "b" * 40]
    prov = json.loads(out.read_text())["provenance"]
    assert prov["commit"] == "b" * 40 and prov["trial_commits"] == {"a" * 40: 1, "b" * 40: 1}


def test_a_test_run_is_not_continued_at_another_commit():
    prov = {"split": "test", "reported": True, "commit": "b" * 40}
    with pytest.raises(SplitProtocolError, match="trials run at commit aaaaaaaa, and this run is at bbbbbbbb"):
        check_log_commits(prov, [{"commit": "a" * 40}, {"commit": "b" * 40}], "results/t1.json")
    check_log_commits(prov, [{"commit": "b" * 40}, {"seed": 1}], "results/t1.json")  # unstamped rows: not held
    check_log_commits({**prov, "split": "validation"}, [{"commit": "a" * 40}], "results/t1.json")
    check_log_commits({**prov, "reported": False}, [{"commit": "a" * 40}], "elsewhere/t1.json")  # a smoke run
    assert trial_commits([{"commit": "a"}, {"commit": "a"}, {}]) == {"a": 2, "unknown": 1}
