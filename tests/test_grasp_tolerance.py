"""``benchmarks.grasp_tolerance``: the rule's grasps on the true shapes, executed again with the hand moved off them."""

from __future__ import annotations

import json

import numpy as np
import pytest

from benchmarks.grasp_tolerance import AXES, main, move_axes, scene_tolerance, summarise


def _row(cls, robust, held):
    """A scene row whose moves hold robustly where ``held[axis]`` lists the signed offsets (mm) that held."""
    moves = [
        {"axis": a, "offset_mm": s * d, "robust_success": s * d in held.get(a, ())}
        for a in AXES
        for d in (5.0, 10.0)
        for s in (-1.0, 1.0)
    ]
    return {"class": cls, "seed": 0, "success": robust, "robust_success": robust, "moves": moves if robust else []}


def test_the_tolerance_is_the_largest_offset_held_at_both_signs_and_every_smaller_one():
    row = _row("a", True, {"closing": (-5.0, 5.0, 10.0), "across": (-5.0, 5.0, -10.0, 10.0), "up": (-10.0, 5.0)})
    assert scene_tolerance(row, "closing", [5.0, 10.0]) == 5.0  # -10 failed
    assert scene_tolerance(row, "across", [5.0, 10.0]) == 10.0
    assert scene_tolerance(row, "up", [5.0, 10.0]) == 0.0  # -5 failed, though -10 held
    assert scene_tolerance(_row("a", False, {}), "up", [5.0, 10.0]) is None
    assert scene_tolerance(row, "up", [5.0, 20.0]) is None  # an offset that was not run
    rows = [row, _row("a", True, {"closing": (-5.0, 5.0, -10.0, 10.0)}), _row("b", False, {})]
    s = summarise(rows, [10.0, 5.0])
    assert (s["a"]["scenes"], s["a"]["ideal_robust"], s["b"]["ideal_robust"], s["all"]["scenes"]) == (2, 2, 0, 3)
    closing = s["a"]["axes"]["closing"]
    assert closing["robust_rate"] == {"-5": 1.0, "+5": 1.0, "-10": 0.5, "+10": 1.0}
    assert (closing["tolerance_mm_median"], closing["tolerance_mm_least"]) == (7.5, 5.0)
    assert s["b"]["axes"]["up"] == {
        "robust_rate": {"-5": None, "+5": None, "-10": None, "+10": None},
        "tolerance_mm_median": None,
        "tolerance_mm_least": None,
    }


def test_the_axes_follow_the_closing_direction():
    c, s = np.cos(0.3), np.sin(0.3)
    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, -s, c], [0.0, c, s], [-1.0, 0.0, 0.0]])  # approach down, closing (-s, c, 0)
    axes = move_axes(T)
    assert np.allclose(axes["closing"], [-s, c, 0.0]) and np.allclose(axes["up"], [0.0, 0.0, 1.0])
    assert abs(axes["across"] @ axes["closing"]) < 1e-12 and abs(axes["across"][2]) < 1e-12


def test_the_benchmark_moves_the_hand_where_it_says_and_resumes(tmp_path, monkeypatch):
    import benchmarks.table1 as table1

    real = table1.trial_plan
    monkeypatch.setattr(table1, "trial_plan", lambda *a, **k: ([t for t in real(*a, **k)[0] if t[0] == "block"], []))
    out = tmp_path / "tolerance.json"
    argv = ["--robot", "katana_gripper", "--trials-per-class", "1", "--no-meshes", "--offsets-mm", "10"]
    assert main([*argv, "--out", str(out)]) == 0
    payload = json.loads(out.read_text())
    (row,) = payload["trials"]
    assert payload["complete"] and payload["provenance"]["split"] == "validation"
    assert row["class"] == "block" and row["robust_success"]  # the rule's grasp of a true block holds it
    assert sorted((m["axis"], m["offset_mm"]) for m in row["moves"]) == sorted(
        (a, s) for a in AXES for s in (-10.0, 10.0)
    )
    for m in row["moves"]:  # the arm's joints solved again put the hand where it was asked to go
        assert m["failure_reason"] == "no_ik" or abs(m["moved_mm"] - m["offset_mm"]) < 0.5, m
    assert set(payload["summary"]["block"]["axes"]) == set(AXES)
    lines = (tmp_path / "tolerance.trials.jsonl").read_text().splitlines()
    assert main([*argv, "--out", str(out)]) == 0  # a rerun finds the scene done and runs it not again
    assert (tmp_path / "tolerance.trials.jsonl").read_text().splitlines() == lines
    with pytest.raises(SystemExit):  # nor continues it with other offsets
        main([*argv[:-1], "5", "--out", str(out)])
