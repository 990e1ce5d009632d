"""Candidate hand centres (grasp_opt.methods.candidates): unchanged where the target mask has valid points, and a
proposal for a target whose mask has none (a dark surface without depth)."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt.methods.candidates import _farthest_points, _local_shape, mask_proposals, select_candidates
from grasp_opt.perception.cloud import CloudIndex, PreparedCloud
from grasp_opt.perception.observation import Observation
from grasp_opt.score.image_term import LOG_HALF, ImageTerm
from grasp_opt.score.model import GraspModel, default_model_path

# an oblique camera 0.6 m above a table at z = 0, looking at the origin (OpenCV: x right, y down, z forward)
K = np.array([[160.0, 0, 87.5], [0, 160.0, 71.5], [0, 0, 1]])
EYE = np.array([-0.5, 0.0, 0.6])


def _camera_pose() -> np.ndarray:
    z = -EYE / np.linalg.norm(EYE)
    x = np.cross(z, [0, 0, 1.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    T[:3, 3] = EYE
    return T


def _box_scene(box_lo, box_hi, dark: bool, rgb: bool = False) -> Observation:
    """Depth of a table (z = 0) with an axis-aligned box on it, ray-cast; the box's pixels are the mask, and
    return no depth when ``dark``."""
    T = _camera_pose()
    h, w = 144, 176
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    d = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1).reshape(-1, 3) @ T[:3, :3].T
    t_table = np.where(d[:, 2] < 0, -EYE[2] / np.minimum(d[:, 2], -1e-9), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):  # slab test of each ray against the box
        t1, t2 = (np.asarray(box_lo) - EYE) / d, (np.asarray(box_hi) - EYE) / d
    t_in, t_out = np.nanmax(np.minimum(t1, t2), 1), np.nanmin(np.maximum(t1, t2), 1)
    on_box = (t_in <= t_out) & (t_in > 0) & (t_in < t_table)
    t = np.where(on_box, t_in, t_table)  # camera z of a point at parameter t is t (rays have camera z = 1)
    depth = np.where(np.isfinite(t), t, 0.0).reshape(h, w)
    mask = on_box.reshape(h, w)
    if dark:
        depth[mask] = 0.0
    image = np.full((h, w, 3), 200, np.uint8) if rgb else None
    if rgb:
        image[mask] = 30
    return Observation.from_depth(depth, K, T, mask=mask, rgb=image)


BOX_LO, BOX_HI = (0.0, -0.04, 0.0), (0.06, 0.04, 0.10)


def _old_select_candidates(cloud, image, k, rng, nms_radius=0.025, max_pool=4000):
    """select_candidates as it was before the mask fallback (commit 687f6ee), for targets with valid points."""
    pool = cloud.target_points
    h = cloud.support_z
    if h is not None:
        above = pool[:, 2] > h + 0.015
        if above.sum() >= k:
            pool = pool[above]
    if len(pool) > max_pool:
        pool = pool[rng.choice(len(pool), max_pool, replace=False)]
    if image.available:
        scores = image.log_prob(pool)
        chosen: list[int] = []
        for i in np.argsort(-scores, kind="stable"):
            if all(np.sum((pool[i] - pool[j]) ** 2) >= nms_radius**2 for j in chosen):
                chosen.append(int(i))
                if len(chosen) == k:
                    break
        idx, source, log_p = np.array(chosen, dtype=int), "image", scores[chosen]
    else:
        idx = _farthest_points(pool, k, rng)
        source, log_p = "cloud", np.full(len(idx), LOG_HALF)
    normals, covs = _local_shape(cloud.index, pool[idx], cloud.camera_position, pool)
    return pool[idx], normals, log_p, source, covs


def _assert_same_as_before(obs: Observation, classifier) -> None:
    cloud = PreparedCloud.from_observation(obs)
    assert cloud.target_points.shape[0] > 0
    for seed in (0, 1, 2):
        new = select_candidates(cloud, ImageTerm(obs, classifier), 10, np.random.default_rng(seed))
        old = _old_select_candidates(cloud, ImageTerm(obs, classifier), 10, np.random.default_rng(seed))
        for a, b in zip((new.points, new.normals, new.log_p_image, new.source, new.covariances), old, strict=True):
            np.testing.assert_array_equal(a, b)


def test_unchanged_when_the_mask_has_valid_points_synthetic():
    classifier = GraspModel.load(default_model_path("wam_barrett")).image_classifier
    _assert_same_as_before(_box_scene(BOX_LO, BOX_HI, dark=False), None)
    _assert_same_as_before(_box_scene(BOX_LO, BOX_HI, dark=False, rgb=True), classifier)


def test_dark_box_synthetic_mask_rays_inside_the_box():
    obs = _box_scene(BOX_LO, BOX_HI, dark=True)
    assert obs.mask.sum() > 100 and obs.point_mask.sum() == 0  # the target is seen, but returns no depth
    cloud = PreparedCloud.from_observation(obs)
    assert abs(cloud.support_z) < 0.01
    c = select_candidates(cloud, ImageTerm(obs, None), 8, np.random.default_rng(0))
    assert c.source == "mask_rays" and len(c.points) == 8
    # within a centimetre of the box (its depth along the view is guessed from its width: 8 cm vs 6 cm)
    lo, hi = np.array(BOX_LO) - 0.01, np.array(BOX_HI) + 0.01
    assert np.all((c.points >= lo) & (c.points <= hi)), c.points
    assert np.all(c.points[:, 2] > 0.015)  # above the support band
    to_camera = (EYE - c.points) / np.linalg.norm(EYE - c.points, axis=1, keepdims=True)
    np.testing.assert_allclose(np.sum(c.normals * to_camera, axis=1), 1.0, atol=1e-9)
    assert c.covariances.shape == (8, 3, 3) and np.all(np.trace(c.covariances, axis1=1, axis2=2) > 0)
    np.testing.assert_array_equal(c.log_p_image, LOG_HALF)
    # with an image classifier the pool is ranked by it
    obs_rgb = _box_scene(BOX_LO, BOX_HI, dark=True, rgb=True)
    classifier = GraspModel.load(default_model_path("wam_barrett")).image_classifier
    ci = select_candidates(
        PreparedCloud.from_observation(obs_rgb), ImageTerm(obs_rgb, classifier), 8, np.random.default_rng(0)
    )
    assert ci.source == "mask_rays+image" and len(ci.points) == 8
    assert np.all(np.diff(ci.log_p_image) <= 0)  # best first


def test_dark_box_without_a_support_plane_uses_the_ring_depth():
    obs = _box_scene(BOX_LO, BOX_HI, dark=True)
    pts = obs.points
    cloud = PreparedCloud(obs, pts, None, CloudIndex(pts))  # as if no support plane had been found
    prop = mask_proposals(cloud)
    assert prop is not None and prop.source == "mask_ring"
    # the ring around the box is the table around its foot and behind it: the pool lies on the box's rays at
    # the ring's median depth, within 10 cm of the box
    centre = (np.array(BOX_LO) + BOX_HI) / 2
    assert np.linalg.norm(prop.pool.mean(0) - centre) < 0.10
    c = select_candidates(cloud, ImageTerm(obs, None), 5, np.random.default_rng(0))
    assert c.source == "mask_ring" and len(c.points) == 5


def test_no_mask_pixels_no_candidates():
    obs = _box_scene(BOX_LO, BOX_HI, dark=True)
    obs.mask = np.zeros_like(obs.mask)
    c = select_candidates(PreparedCloud.from_observation(obs), ImageTerm(obs, None), 5, np.random.default_rng(0))
    assert c.source == "none" and len(c.points) == 0


@pytest.fixture(scope="module")
def dark_ball():
    """Table 1's ball trial 0 for wam_barrett (seed 10000): a dark ball, no depth on it (results/table1_paper)."""
    from sim.episode import Episode

    return Episode.start("wam_barrett", "single", 10_000, object_class="ball")


def test_dark_target_in_the_simulator_gets_candidates_on_it(dark_ball):
    obs = dark_ball.observation
    assert obs.mask.sum() > 50 and obs.point_mask.sum() == 0
    c = select_candidates(PreparedCloud.from_observation(obs), ImageTerm(obs, None), 10, np.random.default_rng(0))
    assert c.source == "mask_rays" and len(c.points) == 10
    truth = dark_ball.truth  # ground truth, for the test only
    centre = truth.transform_object_to_world[truth.target][:3, 3]
    assert np.linalg.norm(c.points.mean(0) - centre) < 0.04  # the ball's radius is a few centimetres


def test_unchanged_when_the_mask_has_valid_points_simulator():
    from sim.episode import Episode

    ep = Episode.start("katana_gripper", "single", 10_001, object_class="ball")
    classifier = GraspModel.load(default_model_path("katana_gripper")).image_classifier
    _assert_same_as_before(ep.observation, None)
    _assert_same_as_before(ep.observation, classifier)
