"""grasp_opt.perception.segmentation: the planner's own target mask, on synthetic clouds and on simulated scenes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_opt import Observation, ObservationError, Segmentation, SegmenterConfig, segment, with_target

# a 176 x 144 camera 1 m above the world origin looking straight down (OpenCV axes; world z up)
K = np.array([[200.0, 0.0, 87.5], [0.0, 200.0, 71.5], [0.0, 0.0, 1.0]])
DOWN = np.eye(4)
DOWN[:3, :3] = np.diag([1.0, -1.0, -1.0])
DOWN[:3, 3] = [0.0, 0.0, 1.0]

# The IoUs measured with the defaults on the fixtures below: single box
# seed 3 0.96; clutter_kitchen seed 0: the plate 0.94, the mug 0.95; clutter_terrain seed 0: the rock 0.98, the
# tube 0.95. The bounds leave room for changes of the simulated scenes.
IOU_SINGLE = 0.9
IOU_CLUTTER = 0.85


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / max((a | b).sum(), 1))


def centroid_pixel(mask: np.ndarray) -> tuple[float, float]:
    v, u = np.nonzero(mask)
    return float(u.mean()), float(v.mean())


# ---------------------------------------------------------------------------------------------- synthetic
def box_surface(lo, hi, step=0.005) -> np.ndarray:
    """Points every ``step`` m on the top and the four sides of the axis-aligned box [lo, hi]."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    xs, ys, zs = (np.arange(a, b + 1e-9, step) for a, b in ((x0, x1), (y0, y1), (z0, z1)))
    top = np.array([(x, y, z1) for x in xs for y in ys])
    sides = [np.array([(x, y, z) for x in xs for z in zs]) for y in (y0, y1)]
    sides += [np.array([(x, y, z) for y in ys for z in zs]) for x in (x0, x1)]
    return np.vstack([top, *sides])


@pytest.fixture(scope="module")
def two_boxes():
    """A 0.8 m table of points at z = 0, box A (10 cm tall) near the middle and box B (6 cm) 25 cm away."""
    rng = np.random.default_rng(0)
    g = np.arange(-0.4, 0.4, 0.006)
    table = np.array([(x, y, 0.0) for x in g for y in g])
    a = box_surface((-0.04, -0.03, 0.0), (0.04, 0.03, 0.10))
    b = box_surface((0.20, 0.10, 0.0), (0.26, 0.18, 0.06))
    pts = np.vstack([table, a, b]) + rng.normal(scale=0.001, size=(len(table) + len(a) + len(b), 3))
    which = np.r_[np.zeros(len(table)), np.ones(len(a)), np.full(len(b), 2)].astype(int)
    return Observation.from_points(pts), which


def test_two_boxes_on_a_plane_without_the_simulator(two_boxes):
    obs, which = two_boxes
    seg = segment(obs, target=(0.23, 0.14, 0.06))  # a point on box B's top
    assert seg.ok and seg.reason == ""
    assert seg.n_clusters == 2 and seg.support_z == pytest.approx(0.0, abs=0.002)
    assert seg.mask is None  # no depth image: a per-point mask only
    high = obs.points[:, 2] > 0.02  # box points above the support's tolerance band (the lowest 12 mm is support)
    assert np.all(which[seg.point_mask] == 2) and np.all(seg.point_mask[(which == 2) & high])
    assert np.all(seg.labels[which == 0] == -1)  # the table is support
    # the clusters are the two boxes, numbered by size (A has more points)
    assert np.all(seg.labels[(which == 1) & high] == 0) and np.all(seg.labels[(which == 2) & high] == 1)
    centre = segment(obs)  # the default camera looks down at the cloud's median: box A is nearest the axis
    assert centre.target_label == 0 and np.all(which[centre.point_mask] == 1)
    with pytest.raises(ObservationError, match="depth image"):
        with_target(obs, seg)


def test_a_cloud_without_a_horizontal_support(two_boxes):
    obs, _ = two_boxes
    rng = np.random.default_rng(1)
    blob = rng.uniform([-0.1, -0.1, 0.0], [0.1, 0.1, 0.4], (3000, 3))  # no dominant height band
    seg = segment(Observation.from_points(blob))
    assert seg.status == "no_support_plane" and "horizontal" in seg.reason
    assert not seg.point_mask.any() and seg.target_label == -1 and seg.n_clusters == 0
    c, s = np.cos(np.radians(8.0)), np.sin(np.radians(8.0))  # the table tilted by 8 degrees about x
    tilted = obs.points @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]]).T
    seg = segment(Observation.from_points(tilted))
    assert seg.status == "no_support_plane" and seg.support_plane is None
    assert segment(Observation.from_points(tilted), config=SegmenterConfig(max_tilt_deg=10.0)).ok


def depth_scene(hole=None):
    """A table 1 m below the camera (depth noise 2 mm) with two box tops, 10 cm and 6 cm above it."""
    depth = 1.0 + np.random.default_rng(2).normal(scale=0.002, size=(144, 176))
    depth[60:80, 80:100] = 0.9  # box A: pixels u 80-99, v 60-79
    depth[20:40, 20:45] = 0.94  # box B
    if hole is not None:
        depth[hole[1], hole[0]] = 0.0
    return Observation.from_depth(depth, K, DOWN)


def test_named_pixel_without_a_return_takes_the_nearest_valid_pixel():
    obs = depth_scene(hole=(90, 70))
    seg = segment(obs, target=(90, 70))
    truth = np.zeros((144, 176), bool)
    truth[60:80, 80:100] = True
    assert seg.ok and seg.target_distance_m == 0.0
    assert seg.mask.shape == (144, 176) and iou(seg.mask, truth) > 0.9
    assert seg.mask[70, 90]  # the hole is enclosed by the box's pixels: filled
    assert segment(obs, target=(30.4, 29.6)).target_label != seg.target_label  # box B
    far = segment(obs, target=(170, 140))  # on the table, far from both boxes
    assert far.status == "no_target_cluster" and "max_target_distance_m" in far.reason
    assert not far.mask.any()


def test_a_bare_synthetic_table_has_no_cluster():
    depth = 1.0 + np.random.default_rng(3).normal(scale=0.02, size=(144, 176))
    seg = segment(Observation.from_depth(depth, K, DOWN))
    assert seg.status == "no_cluster" and seg.support_z == pytest.approx(0.0, abs=0.003)


@pytest.mark.parametrize(
    "target, match",
    [
        ((-1, 5), "outside"),
        ((176, 0), "outside"),
        ((0, 144), "outside"),
        ((np.nan, 3), "finite"),
        ((1, 2, 3, 4), "world point"),
        ("middle", "not known"),
        (None, "target must be"),
    ],
)
def test_malformed_targets_raise(target, match):
    with pytest.raises(ObservationError, match=match):
        segment(depth_scene(), target=target)


def test_a_pixel_needs_a_depth_image(two_boxes):
    with pytest.raises(ObservationError, match="no depth image"):
        segment(two_boxes[0], target=(10, 10))


@pytest.mark.parametrize(
    "change",
    [
        {"plane_tolerance_m": 0.0},
        {"link_radius_m": -0.01},
        {"min_cluster_points": 0},
        {"median_px": 4},
        {"max_tilt_deg": 95.0},
        {"color_link": 0.0},
        {"support_min_fraction": 1.5},
        {"pixel_window_px": -1},
    ],
)
def test_config_validation_names_the_setting(change):
    name = next(iter(change))
    with pytest.raises(ObservationError, match=name):
        segment(depth_scene(), config=SegmenterConfig(**change))


def test_with_target_attaches_the_mask_and_refuses_a_failed_segmentation():
    obs = depth_scene()
    seg = segment(obs, target=(90, 70))
    attached = with_target(obs, seg)
    assert attached is not obs and obs.mask is None
    assert np.array_equal(attached.mask, seg.mask) and np.array_equal(attached.point_mask, seg.point_mask)
    failed = segment(obs, target=(170, 140))
    with pytest.raises(ObservationError, match="no_target_cluster"):
        with_target(obs, failed)
    other = Observation.from_depth(np.ones((72, 88)), K / np.array([[2], [2], [1]]), DOWN)
    with pytest.raises(ObservationError, match="segment this observation"):
        with_target(other, seg)


def test_segmentation_is_a_frozen_record():
    seg = segment(depth_scene())
    assert isinstance(seg, Segmentation)
    with pytest.raises(dataclasses.FrozenInstanceError):
        seg.status = "ok"
    assert set(seg.timings) >= {"denoise", "support", "cluster", "target", "total"}


# ---------------------------------------------------------------------------------------------- simulated
# The ground truth is the scene's (``ep.truth``): an episode's own observation may already carry a mask.
@pytest.fixture(scope="module")
def single_box():
    from sim.episode import Episode

    ep = Episode.start("wam_barrett", "single", seed=3, object_class="box")
    return dataclasses.replace(ep.observation, mask=None), ep.truth.target_mask()


@pytest.fixture(scope="module", params=["clutter_kitchen", "clutter_terrain"])
def clutter(request):
    from sim.episode import Episode

    ep = Episode.start("wam_barrett", request.param, seed=0)
    return dataclasses.replace(ep.observation, mask=None), ep.truth


def test_single_object_matches_the_ground_truth_mask(single_box):
    obs, truth = single_box
    for target in ("center", centroid_pixel(truth)):
        seg = segment(obs, target=target)
        assert seg.ok and seg.n_clusters == 1
        assert iou(seg.mask, truth) > IOU_SINGLE, target
    assert iou(with_target(obs, seg).mask, truth) > IOU_SINGLE


def test_clutter_target_named_by_pixel_or_point(clutter):
    obs, truth = clutter
    target_mask = truth.target_mask()
    by_pixel = segment(obs, target=centroid_pixel(target_mask))
    assert by_pixel.ok and by_pixel.n_clusters >= 5
    assert iou(by_pixel.mask, target_mask) > IOU_CLUTTER
    seen = target_mask.reshape(-1)[obs.pixel_index]
    by_point = segment(obs, target=obs.points[seen].mean(axis=0))  # the target's seen points' centroid (m)
    assert by_point.target_label == by_pixel.target_label
    # the largest other object, named by its pixels' centroid, is another cluster with its own pixels
    sizes = np.array([(truth.object_index == i).sum() for i in range(len(truth.objects))])
    sizes[truth.target] = -1
    other_mask = truth.target_mask(int(np.argmax(sizes)))
    seg = segment(obs, target=centroid_pixel(other_mask))
    assert seg.ok and seg.target_label != by_pixel.target_label
    assert iou(seg.mask, other_mask) > IOU_CLUTTER


def test_a_bare_simulated_table_has_no_cluster(single_box):
    from sim.scene import make_scene

    scene = make_scene("single", "wam_barrett", seed=3, object_class="box")
    bare = dataclasses.replace(scene, objects=[], _models={})  # the same table and sensors, nothing on it
    obs, _ = bare.observe(target_mask=False)
    seg = segment(obs)
    assert seg.status == "no_cluster" and seg.n_clusters == 0
    assert seg.support_z == pytest.approx(segment(single_box[0]).support_z, abs=0.003)
