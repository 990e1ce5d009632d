"""The paired summary of benchmarks.refinement_same_samples on hand-made rows."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benchmarks/ is a folder of the clone, not installed
from benchmarks.refinement_same_samples import paired, sign_test_p  # noqa: E402


def test_sign_test_matches_the_binomial_tail():
    assert sign_test_p(9, 3) == pytest.approx(2 * (1 + 12 + 66 + 220) / 4096)  # 0.146
    assert sign_test_p(3, 9) == sign_test_p(9, 3)
    assert sign_test_p(0, 0) == 1.0 and sign_test_p(5, 5) == 1.0


def test_paired_counts_scene_by_scene_and_skips_unpaired_scenes():
    outcomes = {1: (True, True), 2: (False, True), 3: (False, True), 4: (True, False), 5: (False, False)}
    rows = [
        {"seed": s, "arm": a, "success": v}
        for s, (x, y) in outcomes.items()
        for a, v in (("sampled", x), ("refined", y))
    ]
    rows.append({"seed": 6, "arm": "sampled", "success": True})  # its refined trial has not run yet
    out = paired(rows)
    assert (out["scenes"], out["both"], out["only_refined"], out["only_sampled"], out["neither"]) == (5, 1, 2, 1, 1)
    assert out["gain_points"] == pytest.approx(20.0)
    assert out["sampled_success"] == pytest.approx(0.4) and out["refined_success"] == pytest.approx(0.6)
    assert paired(rows, seeds={2, 4})["scenes"] == 2
