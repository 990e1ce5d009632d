"""Inputs a user can get wrong (docs/bad_inputs.md): each gets a result that says why, or an error or warning
naming the cause and the fix, never a plan on nonsense. The scenes are synthetic depth frames (no simulator):
a table and boxes ray-cast from the simulated Katana scene's camera (176 x 144 pixels, f = 200 px)."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt import GraspPlanner, Observation, ObservationError, method_names
from grasp_opt.perception.cloud import PreparedCloud, check_scene
from grasp_opt.result import NO_GRASP_CAUSES
from kinematics import load_robot

#: the camera of ``make_scene("single", katana_gripper)``: 0.53 m in front of the base, 0.58 m up, pitched down
#: 40 degrees below the horizontal, looking back at the base (OpenCV axes: x right, y down, z forward)
_C, _S = np.cos(np.radians(49.66)), np.sin(np.radians(49.66))
TRANSFORM_CAMERA_TO_WORLD = np.array(
    [[0.0, _C, -_S, 0.528], [1.0, 0.0, 0.0, 0.0], [0.0, -_S, -_C, 0.58], [0.0, 0.0, 0.0, 1.0]]
)
K = np.array([[200.0, 0.0, 87.5], [0.0, 200.0, 71.5], [0.0, 0.0, 1.0]])
SHAPE = (144, 176)
#: a 6 x 10 x 8 cm box 25 cm in front of the Katana's base
BOX = (np.array([0.22, -0.05, 0.0]), np.array([0.28, 0.05, 0.08]))


def depth_frame(boxes=(BOX,), table: bool = True, K: np.ndarray = K, shape=SHAPE, noise: float = 0.0, seed: int = 0):
    """Depth (m, 0 = no return) of a 1.6 x 1.6 m table top at z = 0 (when ``table``) and axis-aligned
    ``boxes`` (each ``(lo, hi)`` corners, m) seen by the camera; with Gaussian range ``noise`` (m)."""
    h, w = shape
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    rays_cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1).reshape(-1, 3)
    R, o = TRANSFORM_CAMERA_TO_WORLD[:3, :3], TRANSFORM_CAMERA_TO_WORLD[:3, 3]
    d = rays_cam @ R.T  # world direction per unit camera depth: the hit's depth is its ray parameter
    t = np.full(len(d), np.inf)
    if table:
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = -o[2] / d[:, 2]
        hit = o[:2] + tt[:, None] * d[:, :2]
        ok = (tt > 0) & np.all(np.abs(hit - [0.4, 0.0]) <= 0.8, axis=1)
        t = np.where(ok, tt, t)
    for lo, hi in boxes:
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (lo - o) / d, (hi - o) / d
        near = np.nanmax(np.minimum(t1, t2), axis=1)
        far = np.nanmin(np.maximum(t1, t2), axis=1)
        ok = (near <= far) & (near > 0)
        t = np.where(ok & (near < t), near, t)
    depth = np.where(np.isfinite(t), t, 0.0).reshape(h, w)
    if noise:
        depth = np.where(depth > 0, depth + np.random.default_rng(seed).normal(0.0, noise, depth.shape), 0.0)
    return depth


@pytest.fixture(scope="module")
def planner():
    return GraspPlanner(load_robot("katana_gripper"))


def _plan_every_method(planner, obs):
    return {m: planner.plan(obs, seed=0, budget=40, method=m) for m in method_names()}


def test_a_cloud_without_a_table_is_no_support_plane_for_every_method(planner):
    box_only = Observation.from_depth(depth_frame(table=False), K, TRANSFORM_CAMERA_TO_WORLD)
    for method, res in _plan_every_method(planner, box_only).items():  # geometric raised coal's InputError
        assert res.status == "no_grasp" and res.cause == "no_support_plane", (method, res.reason)
        assert res.reason.startswith("no support plane") and "table included" in res.reason
        assert res.summary().startswith(f"no grasp ({method}): no support plane")
    from grasp_opt.methods.clearance import clearance_checker  # geometric's checker without the target's column: empty

    assert not clearance_checker(planner.robot, np.zeros((0, 3))).check(planner.robot.theta_home).in_collision
    cropped = Observation.from_points(Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD).points)
    cropped = Observation.from_points(
        cropped.points[np.linalg.norm(cropped.points[:, :2] - [0.25, 0.0], axis=1) < 0.09]
    )
    assert planner.plan(cropped, method="geometric").cause == "no_support_plane"  # the box's own top is no table


def test_a_bare_table_is_no_target(planner):
    bare = Observation.from_depth(depth_frame(boxes=()), K, TRANSFORM_CAMERA_TO_WORLD)  # was "ok" at z = 6 mm
    for method, res in _plan_every_method(planner, bare).items():
        assert res.status == "no_grasp" and res.cause == "no_target", (method, res.reason)
        assert "nothing stands on the support plane" in res.reason and "camera frame" not in res.reason
    with_box = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    assert check_scene(PreparedCloud.from_observation(with_box)) is None
    # a target mask on the table only: no target either
    mask = np.zeros(SHAPE, bool)
    mask[60:80, :20] = True  # the left edge of the image: table, 0.4 m beside the box
    masked = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD, mask=mask)
    assert planner.plan(masked, method="paper").cause == "no_target"


def test_a_camera_frame_cloud_declared_world_is_refused_with_the_frame_fix(planner):
    world = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    T = TRANSFORM_CAMERA_TO_WORLD
    in_camera = (world.points - T[:3, 3]) @ T[:3, :3]  # what the sensor's driver writes
    wrong = Observation.from_points(in_camera)  # as Observation.load(path, frame="world") reads it
    for method, res in _plan_every_method(planner, wrong).items():
        assert res.cause == "no_support_plane", (method, res.reason)
        assert "tilted" in res.reason and "camera frame" in res.reason and "transform_camera_to_world" in res.reason
    assert "pose_from_support" in res.reason
    right = Observation.from_camera_points(in_camera, T)
    assert check_scene(PreparedCloud.from_observation(right)) is None
    from grasp_opt.perception.camera_pose import (
        pose_from_support,  # the fix the message names, without a calibrated pose
    )

    found = Observation.from_camera_points(in_camera, pose_from_support(in_camera).transform_camera_to_world)
    assert check_scene(PreparedCloud.from_observation(found)) is None


def test_a_tilted_band_taken_for_the_support_is_no_support_plane():
    # a plane tilted 45 degrees over 6 cm of height: the height histogram finds a band in it
    rng = np.random.default_rng(0)
    uv = rng.uniform(-0.5, 0.5, (4000, 2))
    plane = np.column_stack([uv[:, 0], uv[:, 1], 0.5 + 0.06 * uv[:, 0]])
    tilt = np.radians(45.0)
    R = np.array([[np.cos(tilt), 0, -np.sin(tilt)], [0, 1, 0], [np.sin(tilt), 0, np.cos(tilt)]])
    cloud = PreparedCloud.from_observation(Observation.from_points(plane @ R.T))
    problem = check_scene(cloud)
    assert problem is not None and problem.cause == "no_support_plane" and "camera frame" in problem.reason


def test_the_causes_are_the_documented_ones(planner):
    assert set(NO_GRASP_CAUSES) == {"no_support_plane", "no_target", "no_feasible_grasp", "no_path"}
    far = Observation.from_points(
        Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD).points + [4, 4, 0]
    )
    res = planner.plan(far, seed=0, budget=20)
    assert res.cause == "no_feasible_grasp" and "unreachable" in res.reason
    ok = planner.plan(Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD), seed=0, budget=40)
    assert ok.ok and ok.cause is None and ok.fallback is None
    assert BOX[0][0] - 0.02 < ok.transform_hand_to_world[0, 3] < BOX[1][0] + 0.02


def test_a_fallback_is_named_by_the_result_and_its_summary(planner):
    from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps

    obs = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    res = planner.plan(obs, seed=0, budget=40, method=GeometricGrasps(GeometricConfig(max_ik=0)))  # no rule grasp
    assert res.ok and res.method == "geometric" and res.fallback == "paper" and res.method_used == "geometric -> paper"
    assert res.summary().startswith("grasp (geometric -> paper: none of the 0 best section grasps can be reached")
    assert res.diagnostics["fallback"]["method"] == "paper"
    own = planner.plan(obs, seed=0, method="geometric")
    assert own.ok and own.fallback is None and own.summary().startswith("grasp (geometric) at")


def test_repeated_points_are_kept_once_in_their_first_place():
    cloud = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD).points
    hover = cloud[:1] + [0.0, 0.0, 0.1]  # one point 10 cm above the scene, repeated: was planned on as an object
    pts = np.vstack([cloud[:50], np.repeat(hover, 200, axis=0), cloud[50:], cloud[:7]])
    obs = Observation.from_points(pts, TRANSFORM_CAMERA_TO_WORLD)
    assert obs.dropped_duplicate == 199 + 7 and obs.n_points == len(cloud) + 1
    np.testing.assert_array_equal(obs.points, np.vstack([cloud[:50], hover, cloud[50:]]))
    assert Observation.from_points(cloud, TRANSFORM_CAMERA_TO_WORLD).dropped_duplicate == 0


def test_no_return_codes_and_far_points_are_dropped_and_counted(tmp_path):
    from PIL import Image

    from grasp_opt.perception.io import write_ply
    from grasp_opt.perception.observation import DEFAULT_MAX_RANGE_M

    depth_mm = np.round(depth_frame() * 1000).astype(np.uint16)
    holes = int((depth_mm == 0).sum())
    depth_mm[depth_mm == 0] = 65535  # the sensor's "no return" code: was kept as points 65 m away
    Image.fromarray(depth_mm).save(tmp_path / "d.png")
    obs = Observation.load(tmp_path / "d.png", K=K, transform_camera_to_world=TRANSFORM_CAMERA_TO_WORLD)
    assert obs.dropped_invalid == holes and obs.dropped_far == 0
    assert np.linalg.norm(obs.points - obs.camera_position, axis=1).max() < 2.0
    far = depth_frame()
    far[70, 80] = 1e6  # one pixel a thousand kilometres out (made plans 8-10x slower)
    np.save(tmp_path / "far.npy", far)
    obs = Observation.load(tmp_path / "far.npy", K=K, transform_camera_to_world=TRANSFORM_CAMERA_TO_WORLD)
    assert obs.dropped_far == 1 and DEFAULT_MAX_RANGE_M == 10.0
    kept = Observation.from_depth(far, K, TRANSFORM_CAMERA_TO_WORLD, max_range=None)  # no limit, as asked
    assert kept.dropped_far == 0 and kept.n_points == obs.n_points + 1
    pts = np.vstack([obs.points, [[1e6, 0.0, 0.0]]])
    write_ply(pts, tmp_path / "c.ply")
    cloud = Observation.load(tmp_path / "c.ply", frame="world", transform_camera_to_world=TRANSFORM_CAMERA_TO_WORLD)
    assert cloud.dropped_far == 1 and cloud.n_points == len(pts) - 1
    with pytest.raises(ObservationError, match="max_range must be a positive distance"):
        Observation.from_depth(far, K, TRANSFORM_CAMERA_TO_WORLD, max_range=-1.0)


def test_implausible_intrinsics_warn_with_the_numbers():
    import warnings

    from grasp_opt import ImplausibleInputWarning

    depth = np.full((480, 640), 1.0)
    kinect = np.array([[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]])
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleInputWarning)
        Observation.from_depth(depth, kinect, TRANSFORM_CAMERA_TO_WORLD)
    short = kinect.copy()
    short[0, 0] = short[1, 1] = 150.0  # the reviewer's: a 6 x 10 cm box came out 21 x 34 cm
    with pytest.warns(ImplausibleInputWarning, match=r"fx 150, fy 150 px\) gives the 640 x 480 image a 130 x 116 deg"):
        Observation.from_depth(depth, short, TRANSFORM_CAMERA_TO_WORLD)
    # the support plane's size contradicts the intrinsics: tens of metres of table
    rng = np.random.default_rng(0)
    table = np.column_stack([rng.uniform(-15, 15, (3000, 2)), rng.normal(0, 0.002, 3000)])
    box = np.column_stack([rng.uniform(-0.5, 0.5, (300, 2)), rng.uniform(0.05, 0.3, 300)])
    wide = Observation.from_points(np.vstack([table, box]), max_range=None)
    with pytest.warns(ImplausibleInputWarning, match=r"support plane spans 2\d\.\d x 2\d\.\d m"):
        assert check_scene(PreparedCloud.from_observation(wide)) is None


def test_unit_advice_reads_the_extent_too():
    rng = np.random.default_rng(0)
    scene_mm = np.column_stack([rng.uniform(-280, 280, (2000, 2)), rng.uniform(0, 80, 2000)])  # near the origin
    assert np.median(np.linalg.norm(scene_mm, axis=1)) < 250  # the distance alone said centimetres
    with pytest.raises(ObservationError, match=r"millimetres .*0\.5\d m across\). Pass metres \(divide by 1000\)"):
        Observation.from_points(scene_mm)
    with pytest.raises(ObservationError, match=r"centimetres .*divide by 100\)"):
        Observation.from_points(scene_mm / 10 + [80.0, 0.0, 0.0])  # the same scene in centimetres, 0.8 m out
    from grasp_opt import ImplausibleInputWarning

    with pytest.warns(ImplausibleInputWarning, match=r"beyond max_range = 10 m .*centimetres\?"):
        near = Observation.from_points(scene_mm / 10)  # centimetres 22 "m" from the origin: cut by the range
    assert near.dropped_far > 0.1 * len(scene_mm)


def test_a_camera_looking_away_from_the_table_says_so(planner):
    wall = (np.array([-0.6, -1.0, -0.5]), np.array([-0.5, 1.0, 1.5]))  # a wall behind the table, no table seen
    res = planner.plan(
        Observation.from_depth(depth_frame(boxes=(wall, BOX), table=False), K, TRANSFORM_CAMERA_TO_WORLD)
    )
    assert res.cause == "no_support_plane" and "the camera does not see one" in res.reason, res.reason
    assert "reach" not in res.reason


@pytest.mark.parametrize(
    ("where", "expected"),
    [
        ("upside_down", "the base is upside down (its z axis points along (0.00, 0.00, -1.00)"),
        ("far_below", "the base is far below the target: 0.7"),
    ],
)
def test_a_misplaced_base_is_named_not_called_reachable(where, expected):
    robot = load_robot("katana_gripper")
    T = np.eye(4)
    if where == "upside_down":
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # was "the target ... is reachable" with 96 of 120 IK failures
    else:
        T[2, 3] = -0.7
    obs = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    res = GraspPlanner(robot.placed(T)).plan(obs, seed=0, budget=60)
    assert res.status == "no_grasp" and res.reason.startswith(expected), res.reason
    assert "is reachable" not in res.reason


def test_a_base_among_the_objects_is_named(planner):
    from grasp_opt.planner import placement_hint

    under = (np.array([-0.05, -0.05, 0.0]), np.array([0.05, 0.05, 0.06]))  # a box on the base's spot
    cloud = PreparedCloud.from_observation(
        Observation.from_depth(depth_frame(boxes=(BOX, under)), K, TRANSFORM_CAMERA_TO_WORLD)
    )
    hint = placement_hint(planner.robot, cloud)  # the identity base, in a frame whose origin is on the table
    assert hint.startswith("the base at (0.000, 0.000, 0.000) stands on the support plane among the objects")
    assert "transform_base_to_world is the identity" in hint
    assert (
        placement_hint(
            planner.robot,
            PreparedCloud.from_observation(Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)),
        )
        is None
    )


def test_the_docs_table_names_tests_that_exist():
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    table = (root / "docs" / "bad_inputs.md").read_text()
    named = re.findall(r"`(test_\w+\.py)(?:::(test_\w+))?`", table)
    last_file = None
    for file, test in named:
        last_file = file
        source = (root / "tests" / file).read_text()
        assert not test or f"def {test}(" in source, f"docs/bad_inputs.md names {file}::{test}, not there"
    for test in re.findall(r"`::(test_\w+)`", table):  # "same file" references
        assert f"def {test}(" in (root / "tests" / "test_bad_inputs.py").read_text(), test
    assert last_file is not None and len(named) >= 15


def test_the_planner_and_the_loader_name_an_argument_of_the_wrong_type():
    from grasp_opt import PlannerInputError

    with pytest.raises(PlannerInputError, match=r"robot must be a kinematics\.Robot; got str .*load_robot\('katana'\)"):
        GraspPlanner("katana")
    robot = load_robot("katana_gripper")
    with pytest.raises(PlannerInputError, match="model must be a GraspModel, the path of a model file"):
        GraspPlanner(robot, model=123)
    with pytest.raises(PlannerInputError, match="config must be a PlannerConfig"):
        GraspPlanner(robot, config={"approach_planner": "straight"})
    with pytest.raises(ObservationError, match="path must be a file path"):
        Observation.load(5)


def test_points_below_the_table_of_a_posed_depth_frame_are_not_called_a_frame_mistake(planner):
    floor = (np.array([-5.0, -5.0, -0.8]), np.array([5.0, 5.0, -0.75]))  # seen past the table's edge
    depth = depth_frame(boxes=(BOX, floor))
    obs = Observation.from_depth(depth, K, TRANSFORM_CAMERA_TO_WORLD)
    below = int((obs.points[:, 2] < -0.5).sum())
    assert below > 0.05 * obs.n_points
    mask = np.zeros(SHAPE, bool)
    mask.flat[np.flatnonzero(np.isclose(depth, depth.max()))[:3]] = True  # a detector's mask of three pixels
    result = planner.plan(Observation.from_depth(depth, K, TRANSFORM_CAMERA_TO_WORLD, mask=mask), seed=0, budget=40)
    assert result.cause == "no_target" and "lie below it (the floor" in result.reason
    assert "camera frame" not in result.reason  # the frame was posed: the hint to pass a pose would mislead


def test_an_observation_built_or_changed_by_hand_is_checked_before_planning(planner):
    good = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    nan = good.points.copy()
    nan[5] = np.nan
    cases = [
        (Observation(nan, TRANSFORM_CAMERA_TO_WORLD), "observation.points must be finite"),
        (Observation(good.points[:, :2], TRANSFORM_CAMERA_TO_WORLD), r"must be an \(N, 3\) numpy array"),
        (Observation(good.points.tolist(), TRANSFORM_CAMERA_TO_WORLD), r"must be an \(N, 3\) numpy array"),
        (Observation(good.points, None), "transform_camera_to_world is None"),
        (Observation(np.empty((0, 3)), TRANSFORM_CAMERA_TO_WORLD), "no valid 3-D point"),
    ]
    changed = Observation.from_depth(depth_frame(), K, TRANSFORM_CAMERA_TO_WORLD)
    changed.mask = np.zeros(SHAPE[::-1], bool)  # set after construction, transposed
    cases.append((changed, r"observation\.mask must be a boolean image of the depth image's shape \(144, 176\)"))
    for obs, pattern in cases:
        with pytest.raises(ObservationError, match=pattern):
            planner.plan(obs, seed=0, budget=40)
    assert good.check() is good
