"""The features psi(R, theta) on hand-built clouds where the answer is known."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from grasp_opt.perception.cloud import CloudIndex
from grasp_opt.score.features import HandGeometry, compute_features, feature_names
from grasp_opt.score.features.family import PCA_RADII_M
from grasp_opt.score.features.presence import SPHERE_RADII_M

HAND = HandGeometry((-0.06, -0.06, -0.06), (0.06, 0.06, 0.06), 0.11, 2)
EYE = np.eye(3)[None]


def _grid(xs, ys, zs, step=0.01):
    """Points at the centres of 1 cm voxels, so the fine voxel reduction keeps every one."""
    g = np.stack(np.meshgrid(*[np.arange(a, b, step) + step / 2 for a, b in (xs, ys, zs)], indexing="ij"), -1)
    return g.reshape(-1, 3)


def _f(cloud, c, R=None, dirs=None):
    R = np.eye(3) if R is None else R
    dirs = np.stack([R[:, 1], R[:, 2]]) if dirs is None else dirs
    F = compute_features(cloud, np.atleast_2d(c), R[None], dirs[None], HAND)[0]
    return dict(zip(feature_names(2), F, strict=True))


def test_sphere_and_enclosed_counts_equal_brute_force():
    rng = np.random.default_rng(0)
    cloud = CloudIndex(_grid((-0.1, 0.1), (-0.1, 0.1), (-0.05, 0.05)))
    for _ in range(10):
        c = rng.uniform(-0.03, 0.03, 3) + 0.0013
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R *= np.sign(np.linalg.det(R))
        f = _f(cloud, c, R)
        for r in SPHERE_RADII_M:
            pts = cloud.points if r <= PCA_RADII_M[0] + 1e-12 else cloud.coarse_points
            n = np.sum(np.linalg.norm(pts - c, axis=1) <= r)
            assert f[f"sphere_r{int(r * 100)}cm"] == pytest.approx(np.log1p(n))
        local = (cloud.coarse_points - c) @ R
        inside = np.all(np.abs(local) <= 0.06, axis=1) & (np.linalg.norm(cloud.coarse_points - c, axis=1) <= 0.11)
        assert f["enclosed"] == pytest.approx(np.log1p(inside.sum()))
        assert f["nearest_m"] == pytest.approx(cKDTree(cloud.points).query(c)[0])


def test_symmetry_is_zero_for_a_symmetric_set_and_one_for_a_one_sided_set():
    half = _grid((-0.04, 0.04), (-0.04, 0.04), (0.0, 0.04))
    sym = CloudIndex(np.vstack([half, half * [1, 1, -1]]))
    f = _f(sym, np.zeros(3))
    assert f["sym_near"] == 0 and f["sym_enclosed"] == 0 and f["sym_empty"] == 0
    one = CloudIndex(half + [0, 0, 0.001])
    f = _f(one, np.zeros(3))
    assert f["sym_near"] == 1 and f["sym_enclosed"] == 1
    far = CloudIndex(half + [1.0, 0, 0])
    f = _f(far, np.zeros(3))
    assert f["sym_near"] == 1 and f["sym_empty"] == 1


def test_planarity_on_a_plane():
    plane = CloudIndex(_grid((-0.1, 0.1), (-0.02, 0.02), (0.0, 0.01)))  # a strip in z = 0.005, long along x
    c = np.array([0.0, 0.0, 0.005])
    # fingers closing along the plane's normal (z): the ideal grasp
    R = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # columns: approach x, closing z, lateral -y
    f = _f(plane, c, R, dirs=np.array([[0, 0, 1.0], [0, 0, 1.0]]))
    assert f["pca3_s3_f1"] == pytest.approx(1.0) and f["pca3_s1_f1"] == pytest.approx(0.0, abs=1e-9)
    assert f["pca3_d3_f1"] == pytest.approx(0.0, abs=1e-12) and f["pca3_d1_f1"] == pytest.approx(0.0, abs=1e-12)
    assert f["pca3_l3_l1"] == pytest.approx(0.0, abs=1e-12) and f["pca3_degenerate"] == 0
    # fingers closing along the strip (x, the largest variance): the worst direction
    f = _f(plane, c, dirs=np.array([[1.0, 0, 0], [1.0, 0, 0]]))
    assert f["pca3_s1_f1"] == pytest.approx(1.0) and f["pca3_s3_f1"] == pytest.approx(0.0, abs=1e-9)
    assert f["pca3_d1_f1"] == pytest.approx(1.0) and f["pca3_d3_f1"] == pytest.approx(1.0)
    lam_ratio = f["pca3_l2_l1"]
    assert f["pca3_d2_f1"] == pytest.approx((1 - lam_ratio) ** 2)


def test_degenerate_neighbourhoods_get_their_defined_values():
    cloud = CloudIndex(np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0]]))
    f = _f(cloud, np.zeros(3))
    assert f["pca3_degenerate"] == 1 and f["pca6_degenerate"] == 1
    assert all(f[f"pca3_{k}{i}_f{j}"] == 0 for k in "sd" for i in (1, 2, 3) for j in (1, 2))
    line = CloudIndex(_grid((-0.03, 0.03), (0.0, 0.01), (0.0, 0.01)))  # collinear: l1 - l3 > 0, l2 = l3 = 0
    f = _f(line, np.array([0.0, 0.005, 0.005]))
    assert f["pca3_degenerate"] == 0 and f["pca3_l2_l1"] == pytest.approx(0.0, abs=1e-12)


def test_vectorised_equals_one_at_a_time():
    rng = np.random.default_rng(3)
    cloud = CloudIndex(rng.uniform(-0.15, 0.15, (3000, 3)))
    M = 20
    c = rng.uniform(-0.1, 0.1, (M, 3))
    R = np.stack([np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(M)])
    dirs = np.stack([R[:, :, 1], R[:, :, 2]], 1)
    batch = compute_features(cloud, c, R, dirs, HAND)
    for m in range(M):
        np.testing.assert_allclose(
            batch[m], compute_features(cloud, c[m : m + 1], R[m : m + 1], dirs[m : m + 1], HAND)[0]
        )
    assert batch.shape == (M, len(feature_names(2)))


def test_support_plane_is_left_out_and_heights_are_measured_from_it():
    table = _grid((-0.2, 0.2), (-0.2, 0.2), (-0.01, 0.0))  # the support surface, z = -0.005
    box = _grid((-0.02, 0.02), (-0.02, 0.02), (0.0, 0.05))
    cloud = CloudIndex(np.vstack([table, box]), support_z=-0.005)
    assert len(cloud.points) == np.sum(box[:, 2] > 0.005)  # only the object, above the 1 cm band, counts
    c = np.array([0.1, 0.1, 0.03])  # beside the box, over the table
    tips = np.array([[[0.1, 0.1, 0.01], [0.1, 0.12, -0.02]]])
    F = compute_features(cloud, c[None], EYE, np.stack([np.eye(3)[1], np.eye(3)[2]])[None], HAND, tips)[0]
    f = dict(zip(feature_names(2), F, strict=True))
    assert f["sphere_r3cm"] == 0  # the table under the hand no longer counts as presence
    assert f["centre_height_m"] == pytest.approx(0.035) and f["tip_clearance_m"] == pytest.approx(-0.015)
