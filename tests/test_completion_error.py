"""``benchmarks.completion_error``: the rule's completion against the true shape, on known geometry and on a scene."""

from __future__ import annotations

import json

import numpy as np
import pytest

from benchmarks.completion_error import ERRORS, completion_errors, main, summarise
from grasp_opt.methods.geometric import complete_to_support
from kinematics.surface_samples import box_surface_points

CAMERA = np.array([-1.0, 0.0, 1.0])  # looking along +x


def _box(centre) -> tuple[np.ndarray, np.ndarray]:
    """A 6 x 4 x 3 cm box's surface samples standing on z = 0 at ``centre`` (x, y), and its centre."""
    c = np.array([centre[0], centre[1], 0.015])
    return box_surface_points([0.03, 0.02, 0.015], 0.003) + c, c


def test_a_perfect_completion_has_no_error_and_a_shifted_one_the_shift():
    truth, com = _box((0.0, 0.0))
    filled = complete_to_support(truth, 0.0, 0.003, 0.003)
    exact = completion_errors(filled, truth, truth, com, CAMERA)
    for k in ("top_m", "near_m", "far_m", "across_m", "com_across_m"):
        assert abs(exact[k]) < 0.004, k
    assert exact["coverage"] == 1.0
    moved = completion_errors(filled - [0.01, 0.0, 0.0], truth - [0.01, 0.0, 0.0], truth, com, CAMERA)
    assert moved["near_m"] == pytest.approx(exact["near_m"] + 0.01, abs=1e-9)  # 1 cm nearer the camera
    assert moved["far_m"] == pytest.approx(exact["far_m"] - 0.01, abs=1e-9)  # and 1 cm short of the back
    assert moved["com_view_m"] == pytest.approx(exact["com_view_m"] - 0.01, abs=1e-9)
    assert moved["across_m"] == pytest.approx(exact["across_m"], abs=1e-9)
    raised = completion_errors(filled + [0.0, 0.0, 0.02], truth + [0.0, 0.0, 0.02], truth, com, CAMERA)
    assert raised["top_m"] == pytest.approx(exact["top_m"] + 0.02, abs=1e-9)
    assert raised["coverage"] < 0.8  # the bottom 2 cm of the box are no longer covered


def test_completion_errors_refuse_empty_points_and_a_camera_straight_above():
    truth, com = _box((0.0, 0.0))
    with pytest.raises(ValueError, match="needs points"):
        completion_errors(np.zeros((0, 3)), truth, truth, com, CAMERA)
    with pytest.raises(ValueError, match="straight above"):
        completion_errors(truth, truth, truth, com, [0.0, 0.0, 1.0])


def test_the_summary_splits_each_error_by_the_trials_outcome():
    rows = [
        {"robot": "r", "class": "a", "completed": True, "robust_success": ok, **dict.fromkeys(ERRORS, e), "coverage": 1}
        for ok, e in ((True, 0.01), (True, 0.03), (False, 0.05))
    ] + [{"robot": "r", "class": "b", "completed": False}]
    s = summarise(rows)["r"]
    assert s["all"]["scenes"] == 4 and s["all"]["completed"] == 3 and s["b"]["completed"] == 0
    assert s["a"]["top_m"]["mean"] == pytest.approx(0.03)
    assert s["a"]["by_outcome"]["far_m"]["robust"]["mean"] == pytest.approx(0.02)
    assert s["a"]["by_outcome"]["far_m"]["failed"]["mean"] == pytest.approx(0.05)


def test_the_benchmark_measures_real_scenes_and_joins_a_trial_log(tmp_path):
    log = tmp_path / "trials.jsonl"
    trial = {"robot": "katana_gripper", "class": "block", "seed": 2002000, "success": True, "robust_success": False}
    log.write_text(json.dumps(trial) + "\n")
    out = tmp_path / "ce.json"
    argv = ["--robots", "katana_gripper", "--trials-per-class", "1", "--no-meshes", "--outcomes", str(log)]
    assert main([*argv, "--out", str(out)]) == 0
    payload = json.loads(out.read_text())
    assert payload["provenance"]["split"] == "validation" and payload["outcomes"]["matched"] == 1
    rows = {r["class"]: r for r in payload["rows"]}
    assert set(rows) == {"plate", "bowl", "block"} and all(r["completed"] for r in rows.values())
    assert rows["block"]["robust_success"] is False and "robust_success" not in rows["plate"]
    assert all(abs(r["top_m"]) < 0.05 and 0.5 < r["coverage"] <= 1.0 for r in rows.values())
