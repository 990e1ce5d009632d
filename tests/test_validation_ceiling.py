"""``benchmarks.validation_ceiling``: the rule's grasps on the true shapes of validation scenes, beside a method's."""

from __future__ import annotations

import json

from benchmarks.validation_ceiling import main, summarise


def test_the_summary_counts_the_ideal_grasps_and_the_discordance_with_the_method():
    rows = [
        {"class": "a", "seed": 1, "success": True, "robust_success": True},
        {"class": "a", "seed": 2, "success": True, "robust_success": False},
        {"class": "b", "seed": 3, "success": False, "robust_success": False},
    ]
    planner = {
        ("a", 1): {"success": False, "robust_success": False},
        ("b", 3): {"success": True, "robust_success": True},
    }
    s = summarise(rows, planner)
    assert s["a"] == {
        "scenes": 2,
        "ideal_lifts": 2,
        "ideal_robust": 1,
        "compared": 1,
        "method_lifts": 0,
        "method_robust": 0,
        "ideal_only": 1,
        "method_only": 0,
    }
    assert s["all"]["ideal_robust"] == 1 and s["all"]["method_only"] == 1 and s["all"]["compared"] == 2
    assert "compared" not in summarise(rows)["all"]


def test_the_benchmark_executes_the_ideal_grasps_and_resumes(tmp_path):
    log = tmp_path / "planner.trials.jsonl"
    trial = {
        "robot": "katana_gripper",
        "class": "block",
        "seed": 2002000,
        "method": "geometric",
        "success": False,
        "robust_success": False,
    }
    log.write_text(json.dumps(trial) + "\n")
    out = tmp_path / "ceiling.json"
    argv = ["--robot", "katana_gripper", "--trials-per-class", "1", "--no-meshes", "--planner", str(log)]
    assert main([*argv, "--out", str(out)]) == 0
    payload = json.loads(out.read_text())
    assert payload["complete"] and payload["method"] == "geometric" and payload["provenance"]["split"] == "validation"
    rows = {r["class"]: r for r in payload["trials"]}
    assert set(rows) == {"plate", "bowl", "block"}
    assert rows["block"]["success"]  # a block on the table: the rule's grasp of its true shape lifts it
    assert payload["summary"]["block"]["compared"] == 1 and payload["summary"]["plate"]["compared"] == 0
    lines = (tmp_path / "ceiling.trials.jsonl").read_text().splitlines()
    assert main([*argv, "--out", str(out)]) == 0  # a rerun finds every scene done and runs none again
    assert (tmp_path / "ceiling.trials.jsonl").read_text().splitlines() == lines
