"""The compiled proximity tests of the section rule against the k-d tree they replace."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from grasp_opt.perception.proximity import MAX_DENSE_CELLS, Proximity, any_within, first_touch


@pytest.fixture(scope="module")
def cloud():
    rng = np.random.default_rng(0)
    surface = rng.normal(size=(3000, 3))
    return 0.05 * surface / np.linalg.norm(surface, axis=1, keepdims=True)  # a 5 cm sphere's surface


@pytest.mark.parametrize("dense", [True, False])
def test_any_within_equals_the_kd_tree(cloud, dense, monkeypatch):
    if not dense:
        monkeypatch.setattr("grasp_opt.perception.proximity.MAX_DENSE_CELLS", 0)
    prox = Proximity.build(cloud, 0.003)
    assert prox.dense is dense and MAX_DENSE_CELLS > 0
    tree = cKDTree(cloud)
    rng = np.random.default_rng(1)
    for _ in range(200):
        q = rng.uniform(-0.07, 0.07, size=(rng.integers(1, 40), 3))
        expected = bool(np.isfinite(tree.query(q, distance_upper_bound=0.003)[0]).any())
        assert any_within(prox, q, 0.003) is expected
    assert not any_within(prox, np.array([[5.0, 5.0, 5.0], [-9.0, 0.0, 0.0]]), 0.003)  # far outside the grid


@pytest.mark.parametrize("dense", [True, False])
def test_first_touch_equals_the_kd_tree_row_by_row(cloud, dense, monkeypatch):
    if not dense:
        monkeypatch.setattr("grasp_opt.perception.proximity.MAX_DENSE_CELLS", 0)
    prox = Proximity.build(cloud, 0.003)
    tree = cKDTree(cloud)
    rng = np.random.default_rng(2)
    for _ in range(30):
        # a finger of 20 points closing from 9 cm to the centre along a random direction, 60 rows
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        finger = rng.uniform(-0.004, 0.004, size=(20, 3))
        table = np.stack([finger + s * direction for s in np.linspace(0.09, 0.0, 60)])
        angle = rng.uniform(0, np.pi)
        R = np.array([[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]])
        t = rng.uniform(-0.01, 0.01, 3)
        j0 = int(rng.integers(0, 10))
        row, hit, touching = first_touch(prox, table, R, t, j0, 0.002)
        expected = -1
        for j in range(j0, len(table)):
            W = table[j] @ R.T + t
            d, nn = tree.query(W, distance_upper_bound=0.002)
            sel = np.isfinite(d)
            if sel.any():
                expected = j
                np.testing.assert_allclose(hit, cloud[nn[sel]].mean(0), atol=1e-12)
                np.testing.assert_allclose(touching, W[sel].mean(0), atol=1e-12)
                break
        assert row == expected


def test_radii_beyond_the_cell_are_refused(cloud):
    prox = Proximity.build(cloud, 0.003)
    with pytest.raises(ValueError, match="cell"):
        any_within(prox, cloud[:1], 0.004)
    with pytest.raises(ValueError, match="cell"):
        first_touch(prox, cloud[None, :2], np.eye(3), np.zeros(3), 0, 0.004)


def test_voxel_downsample_keeps_the_first_point_of_each_voxel_in_order():
    from grasp_opt.perception.cloud import voxel_downsample

    rng = np.random.default_rng(3)
    p = rng.uniform(-0.3, 0.3, (5000, 3))
    p = np.vstack([p, p[:2500] + 1e-5, rng.uniform(-0.3, 0.3, (10, 3)) * 1e6])  # duplicates and far outliers
    keys = np.floor(p / 0.003).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)  # the row-wise reference
    np.testing.assert_array_equal(voxel_downsample(p, 0.003), p[np.sort(first)])
    assert voxel_downsample(p[:0], 0.003).shape == (0, 3)


def _closing_finger(rng, rows=60):
    """A finger of 40 points in two clumps closing from 9 cm to the centre along a random direction."""
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    finger = np.vstack([rng.uniform(-0.004, 0.004, size=(20, 3)), rng.uniform(0.02, 0.03, size=(20, 3))])
    return np.stack([finger + s * direction for s in np.linspace(0.09, 0.0, rows)])


@pytest.mark.parametrize("dense", [True, False])
def test_first_touch_with_groups_gives_the_same_row_and_means(cloud, dense, monkeypatch):
    from grasp_opt.perception.point_groups import PointGroups

    if not dense:
        monkeypatch.setattr("grasp_opt.perception.proximity.MAX_DENSE_CELLS", 0)
    prox = Proximity.build(cloud, 0.003)
    assert prox.has_bound is dense
    rng = np.random.default_rng(4)
    touched = 0
    for _ in range(40):
        table = _closing_finger(rng)
        groups = PointGroups.build(table)
        assert len(groups.starts) - 1 > 1  # the clumps are separate groups
        angle = rng.uniform(0, np.pi)
        R = np.array([[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]])
        t = rng.uniform(-0.01, 0.01, 3)
        j0 = int(rng.integers(0, 10))
        plain = first_touch(prox, table, R, t, j0, 0.002)
        grouped = first_touch(prox, table, R, t, j0, 0.002, groups)
        assert grouped[0] == plain[0]
        np.testing.assert_array_equal(grouped[1], plain[1])  # the same sums in the same order: bit for bit
        np.testing.assert_array_equal(grouped[2], plain[2])
        touched += plain[0] >= 0
    assert touched > 20


@pytest.mark.parametrize("dense", [True, False])
def test_the_grouped_sweep_and_height_tests_equal_testing_every_point(cloud, dense, monkeypatch):
    from grasp_opt.perception.point_groups import PointGroups
    from grasp_opt.perception.proximity import any_below, sweep_blocked

    if not dense:
        monkeypatch.setattr("grasp_opt.perception.proximity.MAX_DENSE_CELLS", 0)
    prox = Proximity.build(cloud, 0.003)
    tree = cKDTree(cloud)
    rng = np.random.default_rng(5)
    outcomes = set()
    for _ in range(300):
        table = _closing_finger(rng, rows=8)
        hand = table[0] + rng.uniform(-0.06, 0.06, 3)
        angle = rng.uniform(0, 2 * np.pi)
        R = np.array([[np.cos(angle), 0.0, np.sin(angle)], [0.0, 1.0, 0.0], [-np.sin(angle), 0.0, np.cos(angle)]])
        t = rng.uniform(-0.03, 0.03, 3)
        shifts = np.linspace(0.05, 0.0, 6)
        z_min = rng.uniform(-0.1, 0.0)
        W = (hand @ R.T + t)[None] - shifts[:, None, None] * R[:, 0]
        near = np.isfinite(tree.query(W.reshape(-1, 3), distance_upper_bound=0.003)[0]).any()
        expected = bool(W[..., 2].min() < z_min or near)
        assert sweep_blocked(prox, hand, PointGroups.build(hand), R, t, shifts, 0.003, z_min) is expected
        below = bool((table[1:6] @ R[2] + t[2]).min() < z_min)
        assert any_below(table, PointGroups.build(table), R, t, 1, 6, z_min) is below
        outcomes.add((expected, below))
    assert len(outcomes) == 4  # each outcome of both tests was met
