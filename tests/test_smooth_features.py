"""The smooth twins psi~ of the features: they tend to psi as the temperature goes to 0 on real (simulated)
observations, their CasADi gradients equal central finite differences, and the neighbourhood a solve sees has
a fixed size whatever the cloud."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt.perception.cloud import CloudIndex, PreparedCloud
from grasp_opt.refine import Neighbourhood, NeighbourhoodSizes, refinement_problem, smooth_feature_function
from grasp_opt.score.features import HandGeometry, compute_features, feature_names

SIZES = NeighbourhoodSizes()


@pytest.fixture(scope="module")
def observations():
    """Prepared clouds of three classes on the table (the planner's own preparation)."""
    import sim

    out = {}
    for seed, cls in [(1, "mug"), (2, "box"), (3, "bowl")]:
        scene = sim.make_scene("single", "wam_barrett", seed=seed, object_class=cls)
        obs, _ = scene.observe()
        out[cls] = PreparedCloud.from_observation(obs)
    return out


def _frames(index: CloudIndex, rng, n: int):
    """Hand frames near object points: centres within 1 cm of a point, random rotations, fingertips around."""
    for _ in range(n):
        c = index.points[rng.integers(len(index.points))] + rng.normal(0, 0.01, 3)
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R *= np.sign(np.linalg.det(R))
        dirs = np.stack([R[:, 1], 0.8 * R[:, 0] - 0.6 * R[:, 1]])
        yield c, R, dirs, c + rng.normal(0, 0.04, (3, 3))


def _ill_posed(index: CloudIndex, c: np.ndarray) -> set[str]:
    """Planarity columns whose exact value is arbitrary: where two eigenvalues of a neighbourhood's covariance
    lie within 5 % of l1, their eigenvectors (and so s_i, d_i of both) are any rotation of each other."""
    out = set()
    for tag, pts, r in (("pca3", index.points, 0.03), ("pca6", index.coarse_points, 0.06)):
        X = pts[np.linalg.norm(pts - c, axis=1) <= r]
        if len(X) < 3:
            continue
        lam = np.linalg.eigvalsh(np.cov(X.T, bias=True))[::-1]
        for i, k in ((1, 2), (2, 3)):
            if lam[i - 1] - lam[k - 1] < 0.05 * lam[0]:
                out |= {f"{tag}_{a}{j}_f{f}" for a in "sd" for j in (i, k) for f in (1, 2)}
    return out


def _smooth(fn, nb, c, R, dirs, tips, t):
    args = (c, R, dirs.T, tips.T, nb.fine.T, nb.fine_mask[None], nb.coarse.T, nb.coarse_mask[None], nb.base_z, t)
    return np.array(fn(*args)).ravel()


def test_smooth_features_tend_to_the_exact_ones_as_the_temperature_goes_to_zero(observations):
    hand = HandGeometry((-0.085, -0.06, -0.06), (0.04, 0.06, 0.06), 0.11, 2)
    fn = smooth_feature_function(hand, SIZES.n_fine, SIZES.n_coarse, 3)
    names = feature_names(2)
    rng = np.random.default_rng(0)
    checked = 0
    for cls, pc in observations.items():
        for c, R, dirs, tips in _frames(pc.index, rng, 6):
            exact = compute_features(pc.index, c[None], R[None], dirs[None], hand, tips[None])[0]
            nb = Neighbourhood.around(pc.index, c, hand.hand_radius, np.zeros((0, 3)), SIZES)
            assert not any(nb.truncated.values()), f"{cls}: a neighbourhood is full; raise the sizes"
            keep = np.array([n not in _ill_posed(pc.index, c) for n in names])
            errs = [np.abs(_smooth(fn, nb, c, R, dirs, tips, t) - exact)[keep] for t in (0.3, 1e-3, 1e-6)]
            names_kept = [n for n, k in zip(names, keep, strict=True) if k]
            k = int(np.argmax(errs[-1]))
            assert errs[-1][k] < 2e-3, f"{cls}: {names_kept[k]} off by {errs[-1][k]:.2e}"
            assert errs[2].sum() <= errs[1].sum() + 1e-9 <= errs[0].sum() + 2e-9  # cooler is closer
            checked += int(keep.sum())
    assert checked > 0.8 * 18 * len(names)  # the ill-posed columns are a small minority


def test_neighbourhood_has_a_fixed_size_whatever_the_cloud(observations):
    pc = observations["box"]
    c = pc.index.points[0]
    small = CloudIndex(pc.index.points[::7])
    for index in (pc.index, small):
        nb = Neighbourhood.around(index, c, 0.11, np.zeros((4, 3)) + c, SIZES)
        assert nb.fine.shape == (SIZES.n_fine, 3) and nb.fine_mask.shape == (SIZES.n_fine,)
        assert nb.coarse.shape == (SIZES.n_coarse, 3) and nb.clear.shape == (SIZES.n_clear, 3)
        assert np.all(np.linalg.norm(nb.fine[nb.fine_mask == 0] - c, axis=1) > 5.0)  # padding is far away
    assert (
        Neighbourhood.around(small, c, 0.11, c[None], SIZES).fine_mask.sum()
        < Neighbourhood.around(pc.index, c, 0.11, c[None], SIZES).fine_mask.sum() + 1
    )


def test_objective_and_constraint_gradients_equal_central_differences(robot, observations):
    """d/dz of the whole refinement objective (features through the CasADi FK) and of every constraint, the
    contact distances and opposition margins at closure included, over every decision variable (the scaled
    theta, the closure fractions, the slacks)."""
    from grasp_opt.refine import ContactSurface

    pc = observations["mug"]
    problem = refinement_problem(robot)
    rng = np.random.default_rng(3)
    F = problem.n_features
    beta, beta0 = rng.normal(0, 1, F), 0.3
    h = 1e-6
    active = 0
    for _ in range(3):
        theta = robot.random_theta(rng)
        # move the cloud next to this configuration's hand, so that every term is active
        c = robot.hand_pose(theta)[:3, 3]
        shift = c - pc.index.points.mean(axis=0)
        index = CloudIndex(pc.index.points + shift)
        surface = ContactSurface.from_target(index.points, c + [0.0, -1.0, 0.5], None, mirror=False)
        setup = problem.prepare(robot, theta, index, surface, beta, beta0, t=1.0)
        p = setup.params
        z = problem.z_seed(np.clip(setup.closure_seed, 0.2, 0.8)) + rng.normal(0, 0.05, problem.n_z)
        grad = np.array(problem.objective_gradient(z, p)).ravel()
        g0, J = (np.array(v) for v in problem.constraints(z, p))
        for k in range(problem.n_z):
            d = np.zeros(problem.n_z)
            d[k] = h
            fd = (float(problem.objective(z + d, p)[0]) - float(problem.objective(z - d, p)[0])) / (2 * h)
            assert fd == pytest.approx(grad[k], rel=1e-4, abs=1e-5), f"objective, z[{k}]"
            gd = np.array(problem.constraints(z + d, p)[0]) - np.array(problem.constraints(z - d, p)[0])
            np.testing.assert_allclose(gd.ravel() / (2 * h), J[:, k], rtol=1e-4, atol=1e-5, err_msg=f"g, z[{k}]")
        assert np.all(np.isfinite(g0))
        dist = np.array(problem.contact_terms(z, p)[0]).ravel()
        active += int(np.any(np.abs(dist) < 0.05))  # a finger near the surface: the contact rows are exercised
    assert active >= 1


def test_problem_size_does_not_depend_on_the_cloud(wam, observations):
    from grasp_opt.refine import ContactSurface

    problem = refinement_problem(wam)
    sizes = set()
    for pc in observations.values():
        c = pc.index.points[0]
        surface = ContactSurface.from_target(pc.index.points, c + [0.0, -1.0, 0.5], pc.support_z)
        setup = problem.prepare(wam, wam.theta_home, pc.index, surface, np.zeros(problem.n_features), 0.0)
        sizes.add(setup.params.shape)
    assert sizes == {(problem.solver.size_in("p")[0],)}
