"""The image-at-fingertips probe (benchmarks/image_at_fingertips.py): the closing point on the approach axis, the
fingertip statistics, and the blocks it reads from a real scene's images."""

import numpy as np
from scipy.spatial.transform import Rotation

from benchmarks.image_at_fingertips import (
    FEATURE_SETS,
    MOMENT_RADII_PX,
    closing_points,
    fingertip_statistics,
    object_moments,
    pose_image_features,
)
from grasp_opt.score.image_features import image_feature_names
from grasp_opt.score.image_term import ImageTerm


def test_the_closing_point_is_on_the_approach_axis_at_the_fingertips_mean_depth():
    rng = np.random.default_rng(3)
    T = np.tile(np.eye(4), (20, 1, 1))
    T[:, :3, :3] = Rotation.random(20, random_state=4).as_matrix()
    T[:, :3, 3] = rng.normal(size=(20, 3))
    tips = T[:, None, :3, 3] + rng.normal(scale=0.05, size=(20, 3, 3))
    p = closing_points(T, tips)
    along = p - T[:, :3, 3]
    approach = T[:, :3, 0]
    np.testing.assert_allclose(np.cross(along, approach), 0.0, atol=1e-12)  # on the axis
    depth = np.einsum("ij,ij->i", tips.mean(1) - T[:, :3, 3], approach)
    np.testing.assert_allclose(np.einsum("ij,ij->i", along, approach), depth, atol=1e-12)


def test_fingertip_statistics_order_and_skip_fingertips_outside_the_image():
    f = np.array([[[1.0, 5.0], [3.0, 1.0], [np.nan, np.nan]], [[np.nan, np.nan], [np.nan, np.nan], [np.nan, np.nan]]])
    s = fingertip_statistics(f)
    np.testing.assert_array_equal(s["tips_mean"][0], [2.0, 3.0])
    np.testing.assert_array_equal(s["tips_min"][0], [1.0, 1.0])
    np.testing.assert_array_equal(s["tips_max"][0], [3.0, 5.0])
    assert all(np.isnan(v[1]).all() for v in s.values())  # no fingertip in the image: no row


def test_object_moments_give_the_blobs_offset_extent_and_orientation_in_the_closing_axis_frame():
    fg = np.zeros((60, 80))
    fg[28:33, 33:50] = 1.0  # 17 px long along the columns, 5 px across, its centroid 11 px right of (30, 30)
    along_columns = object_moments(fg, np.array([30.0, 30.0]), np.array([1.0, 0.0]), 24, 0.0)
    np.testing.assert_allclose(along_columns[0], np.log1p(85.0))
    np.testing.assert_allclose(along_columns[1:5], [11 / 24, 0.0, 11 / 24, 0.0], atol=1e-12)
    np.testing.assert_allclose(along_columns[5] * 24, np.sqrt((17**2 - 1) / 12))  # a uniform run of 17 pixels
    np.testing.assert_allclose(along_columns[6] * 24, np.sqrt((5**2 - 1) / 12))
    assert along_columns[7] > 0.999  # long along the closing axis
    along_rows = object_moments(fg, np.array([30.0, 30.0]), np.array([0.0, 1.0]), 24, 0.0)
    assert along_rows[7] < 1e-3  # the fingers close across its narrow extent
    np.testing.assert_allclose(along_rows[5:7], along_columns[[6, 5]])
    np.testing.assert_allclose(abs(along_rows[2]), 11 / 24)  # the offset is now across the closing axis
    assert along_rows[1] == 0.0
    np.testing.assert_array_equal(object_moments(fg, np.array([5.0, 5.0]), np.array([1.0, 0.0]), 6, 0.0), 0.0)
    assert np.isnan(object_moments(fg, np.array([200.0, 30.0]), np.array([1.0, 0.0]), 6, 0.0)).all()
    below_level = object_moments(fg, np.array([30.0, 30.0]), np.array([1.0, 0.0]), 24, 1.0)
    np.testing.assert_array_equal(below_level, 0.0)  # weights are the map above the level


def test_the_blocks_read_a_real_scenes_image_at_the_centre_the_fingertips_and_the_closing_point():
    from grasp_opt import GraspPlanner
    from kinematics import load_robot
    from sim.scene import make_scene

    robot = load_robot("wam_barrett")
    scene = make_scene("single", robot, seed=2, object_class="block")
    obs, _ = scene.observe()
    rows = GraspPlanner(scene.robot).score(obs, seed=0, method="geometric")
    theta = np.array([rows.theta[0], rows.theta[0]])
    theta[1, -3:] += 0.3  # the fingers flexed: the fingertips move, the hand centre does not
    robot.set_base(scene.robot.transform_base_to_world)  # the shard's base: its hand poses are in the world frame
    T = np.array([robot.hand_pose(t) for t in theta])
    shard = {
        "transform_base_to_world": scene.robot.transform_base_to_world,
        "depth": obs.depth,
        "K": obs.K,
        "transform_camera_to_world": obs.transform_camera_to_world,
        "rgb": obs.rgb,
        "rgb_K": obs.rgb_K,
        "transform_rgb_camera_to_world": obs.transform_rgb_camera_to_world,
        "transform_hand_to_world": T,
        "theta": theta,
    }
    blocks = pose_image_features(robot, shard)
    assert set(blocks) == {b for s in FEATURE_SETS.values() for b in s}
    n_context = len(image_feature_names()) - len(image_feature_names("filterbank-v1"))
    term = ImageTerm(obs, None)
    assert np.isfinite(blocks["centre"]).all()  # the hand centre is in view
    np.testing.assert_array_equal(blocks["centre"], term.features(T[:, :3, 3]))
    tips = np.array([robot.fingertip_positions(t) for t in theta])
    expected = term.features(tips.reshape(-1, 3)).reshape(2, len(tips[0]), -1)[:, :, -n_context:]
    finite = np.isfinite(expected).all(2).any(1)
    assert finite.all()  # the rule's grasp is in view
    np.testing.assert_allclose(blocks["tips_mean"], np.nanmean(expected, 1))
    assert not np.allclose(blocks["tips_mean"][0], blocks["tips_mean"][1])  # the flexed fingertips read elsewhere
    assert blocks["closing_point"].shape == (2, n_context) and blocks["tips_max"].shape == (2, n_context)
    assert (blocks["tips_min"][finite] <= blocks["tips_max"][finite]).all()
    moments = blocks["object_moments"]
    assert moments.shape == (2, 1 + 9 * len(MOMENT_RADII_PX)) and np.isfinite(moments).all()
    assert moments[0, 0] != moments[1, 0]  # the flexed fingertips are nearer each other in the image
    np.testing.assert_array_equal(moments[0, 1:9], moments[1, 1:9])  # the same centre and closing axis
    assert moments[0, 1] > 0.0  # the block under the rule's hand weighs
