"""The compiled tally against a brute-force count of the same tests, on real observations and edge cases."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grasp_opt.perception.cloud import CloudIndex, prepare_cloud
from grasp_opt.perception.grid import Grid
from grasp_opt.score.features import HandGeometry
from grasp_opt.score.features.tally import tally

BOX = ((-0.02, -0.06, -0.015), (0.07, 0.06, 0.015))


def _brute(points, centres, rotations, radius, radii, moment_radius, lo, hi):
    """The tallies by dense NumPy over every (configuration, point) pair."""
    d = points[None] - centres[:, None]  # (M, N, 3)
    d2 = np.einsum("mni,mni->mn", d, d)
    near = d2 <= radius**2
    within = np.stack([(near & (d2 <= r**2)).sum(1) for r in radii], 1)
    local = np.einsum("mni,mij->mnj", d, rotations)  # R^T d
    enclosed = np.all((local >= np.array(lo)) & (local <= np.array(hi)), axis=2)
    code = 9 * enclosed + 3 * (np.sign(local[..., 2]) + 1) + np.sign(local[..., 0]) + 1
    codes = np.stack([(near & (code == k)).sum(1) for k in range(18)], 1)
    w = (near & (d2 <= moment_radius**2)).astype(float)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    moments = np.stack(
        [(w * q).sum(1) for q in (np.ones_like(x), x, y, z, x * x, x * y, x * z, y * y, y * z, z * z)], 1
    )
    return within, codes, moments


def _random_rotations(rng, M):
    R = np.stack([np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(M)])
    R[:, :, 2] *= np.sign(np.linalg.det(R))[:, None]
    return R


@pytest.mark.parametrize("name", ["wam_clutter_kitchen_2", "katana_single_box_80001"])
def test_tally_equals_brute_force_on_real_observations(name, recorded):
    index = prepare_cloud(recorded(name)[1]).index  # a simulated scene's recorded observation
    rng = np.random.default_rng(1)
    pts = index.coarse_points
    M = 60
    centres = pts[rng.integers(len(pts), size=M)] + rng.normal(0, 0.02, (M, 3))
    R = _random_rotations(rng, M)
    for which, radius, radii, moment_radius in (
        ("fine", 0.03, (0.01, 0.02, 0.03), 0.03),
        ("coarse", 0.11, (0.08,), 0.06),
    ):
        grid = index.grid(which, radius)
        got = tally(grid, centres, R, radius, radii, moment_radius, *BOX)
        points = index.points if which == "fine" else index.coarse_points
        within, codes, moments = _brute(points, centres, R, radius, radii, moment_radius, *BOX)
        np.testing.assert_array_equal(got.within, within)
        np.testing.assert_array_equal(got.codes, codes)
        np.testing.assert_allclose(got.moments, moments, rtol=1e-10, atol=1e-14)
        assert got.within[:, -1].sum() > 0  # the test counted something


def test_radii_beyond_the_tally_radius_count_within_it():
    """A sphere larger than the hand radius (the Katana's 8 cm sphere, 6 cm hand radius) counts the points
    within the hand radius, as the pair query the features were defined on did."""
    rng = np.random.default_rng(2)
    points = rng.uniform(-0.1, 0.1, (2000, 3))
    c = np.zeros((1, 3))
    got = tally(Grid.build(points, 0.06), c, np.eye(3)[None], 0.06, (0.08,), 0.06, *BOX)
    assert got.within[0, 0] == np.sum(np.linalg.norm(points, axis=1) <= 0.06)


def test_grid_over_a_far_outlier_and_centres_outside_it():
    rng = np.random.default_rng(3)
    points = np.vstack([rng.uniform(-0.05, 0.05, (500, 3)), [[1e4, -1e4, 50.0]]])  # a 14 km outlier
    grid = Grid.build(points, 0.03)
    assert grid.keys.nbytes == 8 * len(points)  # memory O(N): no dense array over the 14 km extent
    centres = np.array([[0.0, 0.0, 0.0], [1e4, -1e4, 50.0], [-5.0, 3.0, 1.0], [np.nan, 0.0, 0.0]])
    got = tally(grid, centres, np.tile(np.eye(3), (4, 1, 1)), 0.03, (0.03,), 0.03, *BOX)
    brute, _, _ = _brute(points, centres[:3], np.tile(np.eye(3), (3, 1, 1)), 0.03, (0.03,), 0.03, *BOX)
    assert got.within[:3, 0].tolist() == brute[:, 0].tolist() and brute[1, 0] == 1 and brute[2, 0] == 0
    assert got.within[3].sum() == 0 and got.moments[3].sum() == 0  # a non-finite centre counts nothing


def test_tally_rejects_a_radius_larger_than_the_cells():
    grid = Grid.build(np.zeros((3, 3)), 0.03)
    with pytest.raises(ValueError, match="grid's cell"):
        tally(grid, np.zeros((1, 3)), np.eye(3)[None], 0.05, (0.05,), 0.05, *BOX)


def test_features_share_the_index_grids():
    """Grids are made once per cloud and reused by every batch (the spatial index made once per observation)."""
    rng = np.random.default_rng(4)
    index = CloudIndex(rng.uniform(-0.1, 0.1, (3000, 3)))
    assert index.grid("fine", 0.03) is index.grid("fine", 0.03)
    with pytest.raises(ValueError, match="'fine' or 'coarse'"):
        index.grid("medium", 0.03)


def test_compiled_without_a_writable_cache_warns_and_still_runs(monkeypatch):
    from numba.core import caching

    from grasp_opt.jit import compiled

    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # renamed in Numba 0.61
    monkeypatch.setattr(impl, "_locator_classes", [])  # as on a read-only install with no writable home

    def twice(x):
        return 2.0 * x

    with pytest.warns(RuntimeWarning, match="no writable Numba cache"):
        f = compiled(twice)
    assert f(1.5) == 3.0


def test_grid_refuses_an_extent_its_keys_cannot_hold():
    points = np.array([[0.0, 0.0, 0.0], [1e7, 1e7, 1e7]])  # 10,000 km: not metres of a workspace
    with pytest.raises(ValueError, match="are the points in metres"):
        Grid.build(points, 0.03)


def test_features_of_no_configurations(wam):
    from grasp_opt.score.features import compute_features, feature_names

    index = CloudIndex(np.random.default_rng(5).uniform(-0.1, 0.1, (500, 3)))
    hand = HandGeometry.from_robot(wam)
    F = compute_features(index, np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros((0, hand.n_directions, 3)), hand)
    assert F.shape == (0, len(feature_names(hand.n_directions)))


def test_warm_up_covers_the_planners_calls():
    """After ``warm_up`` (which GraspPlanner calls), planning compiles nothing more: the warm-up used the
    planner's argument types and layouts, so no plan's timings include loading machine code. In a fresh
    process, where no earlier test has compiled anything."""
    import subprocess
    import sys

    code = """
from grasp_opt.score.features import tally as t
from grasp_opt.warm_up import warm_up
from grasp_opt.methods.section_profile import opening_test, section_edges, section_profile
import json, sys
import numpy as np
from grasp_opt import GraspPlanner, Observation
from kinematics import load_robot
warm_up()
kernels = (t._tally_kernel, section_profile, section_edges, opening_test)
before = [list(k.signatures) for k in kernels]
assert all(before), before
entry = json.loads(open(sys.argv[1] + "/recorded.json").read())["katana_single_box_80001"]
robot = load_robot("katana_gripper").placed(np.array(entry["transform_base_to_world"]))
obs = Observation.load(sys.argv[1] + "/katana_single_box_80001.npz")
assert len(GraspPlanner(robot).score(obs, seed=80001, method="paper")) > 0
after = [list(k.signatures) for k in kernels]
assert after == before, (before, after)
print("ok")
"""
    recorded = Path(__file__).resolve().parent / "data" / "recorded"  # a simulated scene's observation
    out = subprocess.run([sys.executable, "-c", code, str(recorded)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]
