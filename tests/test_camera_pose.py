"""pose_from_support: the camera pose of a cloud without one, from its support plane (RANSAC, seeded)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grasp_opt import Observation, ObservationError
from grasp_opt.perception.camera_pose import SupportPose, pose_from_support
from grasp_opt.perception.io import read_pcd

TABLE_MUG = Path(__file__).resolve().parent / "data" / "real" / "gpd" / "table_mug.pcd"


def _look_at(eye, target) -> np.ndarray:
    """transform_camera_to_world of a camera at ``eye`` looking at ``target`` (OpenCV axes, world z up)."""
    z = np.asarray(target, float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = eye
    return T


def _scene(T_camera_to_world, n_table=6000, noise_m=0.002, seed=0):
    """A 0.8 x 0.6 m table at world z = 0 with a 10 cm box on it, in the camera frame, with depth noise."""
    rng = np.random.default_rng(seed)
    table = np.c_[rng.uniform(-0.4, 0.4, n_table), rng.uniform(-0.3, 0.3, n_table), np.zeros(n_table)]
    box = np.c_[rng.uniform(-0.05, 0.05, 800), rng.uniform(0.05, 0.15, 800), np.full(800, 0.10)]
    world = np.vstack([table, box])
    world[:, 2] += rng.normal(scale=noise_m, size=len(world))
    R, t = T_camera_to_world[:3, :3], T_camera_to_world[:3, 3]
    return (world - t) @ R  # world -> camera


def test_recovers_the_table_as_the_world_floor():
    T_true = _look_at(np.array([0.7, 0.1, 0.6]), [0.0, 0.0, 0.0])
    cloud = _scene(T_true)
    pose = pose_from_support(cloud, seed=0)
    assert isinstance(pose, SupportPose)
    T = pose.transform_camera_to_world
    R = T[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) > 0
    world = cloud @ R.T + T[:3, 3]
    table = world[:6000]
    assert abs(float(np.median(table[:, 2]))) < 1e-3  # the table is the world's z = 0 ...
    box_top = float(np.median(world[6000:, 2]))
    assert abs(box_top - 0.10) < 2e-3  # ... and heights above it are kept
    # the camera is on the +z side, at its true height, and +x points from the scene towards it
    camera = T[:3, 3]
    assert abs(camera[2] - 0.6) < 2e-3 and abs(pose.camera_height_m - 0.6) < 2e-3
    true_normal_camera = T_true[:3, :3].T @ [0.0, 0.0, 1.0]
    assert np.degrees(np.arccos(pose.normal_camera @ true_normal_camera)) < 0.5
    axis = R @ [0.0, 0.0, 1.0]  # the optical axis in the world: looking towards -x, no y component
    assert camera[0] > 0.6 and axis[0] < 0 and abs(axis[1]) < 1e-9
    # the origin is the plane under the cloud's median point
    median_world = np.median(cloud, axis=0) @ R.T + T[:3, 3]
    np.testing.assert_allclose(median_world[:2], 0.0, atol=1e-9)
    assert pose.n_points == 6800 and 0.85 < pose.inlier_fraction < 0.9  # the table's share (the box is 12 %)
    assert 0.0015 < pose.residual_m < 0.0025  # about the 2 mm depth noise


def test_seeded_and_count_bounded():
    cloud = _scene(_look_at(np.array([0.6, -0.2, 0.7]), [0.0, 0.0, 0.0]), seed=3)
    a = pose_from_support(cloud, seed=7)
    b = pose_from_support(cloud, seed=7)
    np.testing.assert_array_equal(a.transform_camera_to_world, b.transform_camera_to_world)
    assert a.n_inliers == b.n_inliers and a.residual_m == b.residual_m
    c = pose_from_support(cloud, seed=8, iterations=50)
    assert np.degrees(np.arccos(min(1.0, a.normal_camera @ c.normal_camera))) < 0.2


def test_holes_are_skipped_and_a_straight_down_camera_gets_a_frame():
    T_down = np.eye(4)
    T_down[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking straight down the world's -z
    T_down[:3, 3] = [0.0, 0.2, 1.0]
    cloud = _scene(T_down, noise_m=0.001)
    cloud[::10] = np.nan  # sensor holes
    pose = pose_from_support(cloud)
    assert pose.n_points == len(cloud) - len(cloud[::10]) and not pose.inlier_mask[::10].any()
    T = pose.transform_camera_to_world
    assert abs(T[2, 3] - 1.0) < 2e-3  # 1 m above the table
    # world +x follows the image's bottom edge (camera +y) along the table
    assert (T[:3, :3] @ [0.0, 1.0, 0.0])[0] > 0.99
    obs = Observation.from_camera_points(cloud[np.isfinite(cloud).all(1)], T)
    assert abs(float(np.median(obs.points[:, 2]))) < 2e-3


def test_no_plane_and_bad_input_are_refused():
    rng = np.random.default_rng(0)
    blob = rng.normal(size=(3000, 3)) * 0.1 + [0.0, 0.0, 1.0]  # a ball of points: no plane holds 20 %
    with pytest.raises(
        ObservationError,
        match=r"no support plane: the best plane holds \d+ of 3000 points \(\d+%\) "
        r"within 10 mm, fewer than min_inlier_fraction = 20%\. Keep some of the table",
    ):
        pose_from_support(blob)
    plane = np.c_[rng.uniform(-1, 1, (500, 2)), np.ones(500)]
    cases = [
        (plane[:, :2], {}, r"points_camera must be an \(N, 3\) array"),
        (plane[:50], {}, r"points_camera holds 50 finite point\(s\); at least 100"),
        (plane * 1000, {}, r"median \d+ m from the camera: it looks like millimetres"),
        (plane, {"distance_threshold_m": 0.0}, "distance_threshold_m must be a positive distance"),
        (plane, {"iterations": 0}, "iterations must be an integer >= 1"),
        (plane, {"min_inlier_fraction": 1.5}, r"min_inlier_fraction must be in \(0, 1\]"),
        (plane, {"max_behind_fraction": -0.1}, r"max_behind_fraction must be in \[0, 1\]"),
        (np.c_[np.linspace(0, 1, 200), np.zeros(200), np.ones(200)], {}, "collinear"),
    ]
    for points, kwargs, pattern in cases:
        with pytest.raises(ObservationError, match=pattern):
            pose_from_support(points, **kwargs)


def test_a_face_with_the_object_behind_it_is_no_support():
    """A 10 cm cube seen from a corner, without a table: each face holds a third of the points, but the other
    two faces lie behind it."""
    rng = np.random.default_rng(0)
    faces = []
    for axis in range(3):
        face = rng.uniform(-0.05, 0.05, (1500, 3))
        face[:, axis] = 0.05
        faces.append(face)
    T = _look_at(np.array([0.6, 0.6, 0.6]), [0.0, 0.0, 0.0])
    cloud = (np.vstack(faces) - T[:3, 3]) @ T[:3, :3]
    with pytest.raises(
        ObservationError,
        match=r"no support plane: the best plane holds \d+ of 4500 points but has "
        r"\d+ \(5\d%\) more than 20 mm behind it, more than max_behind_fraction = 25%",
    ):
        pose_from_support(cloud)
    face = pose_from_support(cloud, max_behind_fraction=1.0)  # without the test, a face is taken for the table
    assert 0.33 <= face.inlier_fraction < 0.45 and face.n_behind > 0.5 * face.n_points  # a face and its rims


def test_gpd_table_mug():
    """GPD's tutorial cloud (tests/data/real/README.md): a mug on a table, in the camera frame, no pose."""
    points_camera = read_pcd(TABLE_MUG)
    pose = pose_from_support(points_camera)
    assert pose.n_points == 9632 and pose.inlier_fraction > 0.8
    assert pose.residual_m < 0.0015  # the Kinect-style sensor's table is flat to about 1 mm
    assert 0.50 < pose.camera_height_m < 0.56
    obs = Observation.load(TABLE_MUG, transform_camera_to_world=pose.transform_camera_to_world)
    heights = obs.points[~pose.inlier_mask, 2]
    assert 0.09 < float(np.max(heights)) < 0.12  # the mug's rim, about 10 cm above the table
    assert obs.camera_position[0] > 0.4  # the camera looks towards -x
    assert pose.n_behind == 0
    # the cloud cropped to the mug alone: its side is the largest plane, with the rest of the mug behind it
    with pytest.raises(ObservationError, match=r"no support plane: .* \(4\d%\) more than 20 mm behind it"):
        pose_from_support(points_camera[~pose.inlier_mask])


def test_gqcnn_frame_agrees_with_its_calibration():
    """GQ-CNN's PrimeSense frame has a calibrated pose (primesense.tf): the plane found agrees with its table."""
    from grasp_opt.perception.io import load_depth, read_camera_pose, read_intrinsics
    from grasp_opt.perception.observation import backproject

    gqcnn = TABLE_MUG.parent.parent / "gqcnn"
    points_camera = backproject(load_depth(gqcnn / "depth_0.png"), read_intrinsics(gqcnn / "primesense.intr").K)
    pose = pose_from_support(points_camera)
    T_file = read_camera_pose(gqcnn / "primesense.tf").transform_camera_to_world
    up_camera = T_file[:3, :3].T @ [0.0, 0.0, 1.0]  # the calibrated world's z in the camera frame
    assert np.degrees(np.arccos(pose.normal_camera @ up_camera)) < 1.0
    table_z_file = float(np.median((points_camera[pose.inlier_mask] @ T_file[:3, :3].T + T_file[:3, 3])[:, 2]))
    assert abs((T_file[2, 3] - table_z_file) - pose.camera_height_m) < 0.005  # the camera's height above the table
