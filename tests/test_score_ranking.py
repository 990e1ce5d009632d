"""The score-ranking figures (benchmarks/score_ranking.py): per scene, the labels of the score's ranks 1-3 among
its first ``per_scene`` candidates and their mean (a random choice), on a hand-made example."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks.score_ranking import ranking_figures


def test_ranking_figures_count_each_scene_once_from_its_first_candidates():
    # scene 0: the best-scored candidate holds, rank 2 fails; scene 1: the best fails, rank 2 holds; scene 2 has
    # too few candidates to rank; scene 3's seventh row (an explored copy) scores highest but is not a candidate
    score = np.array([0.9, 0.5, 0.1, 0.2, 0.8, 0.7, 0.4, 0.3, 0.2, 0.1, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 9.0])
    label = np.array([1, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 1], bool)
    scene = np.array([0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 3, 3, 3, 3, 3, 3, 3])
    f = ranking_figures(score, label, scene, per_scene=6)
    assert f["scenes"] == 3
    assert f["top1_rate"] == pytest.approx(1 / 3)  # scenes 0, 1, 3: 1, 0, 0
    assert f["rank2_rate"] == pytest.approx(1 / 3)  # 0, 1, 0
    assert f["random_rate"] == pytest.approx((2 / 4 + 1 / 4 + 1 / 6) / 3)
    assert f["top1_gain_over_random"] == pytest.approx(f["top1_rate"] - f["random_rate"])
    assert f["best_possible_rate"] == pytest.approx(1.0)  # each scene holds a success among its six candidates
    assert f["best_possible_gain_over_random"] == pytest.approx(f["best_possible_rate"] - f["random_rate"])
    assert f["top1_vs_rank2"]["wins"] == 1 and f["top1_vs_rank2"]["losses"] == 1
    lo, hi = f["top1_gain_over_random_ci"]
    none_hold = ranking_figures(score, np.zeros_like(label), scene, per_scene=6)
    assert none_hold["best_possible_rate"] == 0.0 and none_hold["top1_rate"] == 0.0  # nothing to rank: no gain
    assert lo <= f["top1_gain_over_random"] <= hi
