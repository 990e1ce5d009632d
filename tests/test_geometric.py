"""The ``geometric`` method: the section-grasp rule on the observed target (grasp_opt.methods.geometric)."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt import PointObject, section_grasps
from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.geometric import (
    GeometricConfig,
    GeometricGrasps,
    capped_heights,
    complete_target,
    complete_to_support,
    filtered_twins_near,
    largest_cluster,
    near_target,
    neighbour_checker,
    neighbours_of,
    open_top,
    silhouette_prism,
    standing_wall,
)
from grasp_opt.perception.cloud import PreparedCloud, masked_median_points, voxel_downsample
from kinematics import load_robot
from kinematics.surface_samples import box_surface_points
from sim.episode import Episode


def test_largest_cluster_leaves_stray_points_out():
    rng = np.random.default_rng(0)
    body = rng.uniform(-0.03, 0.03, (500, 3))
    stray = np.array([[0.2, 0.0, 0.0], [0.0, 0.3, 0.1]])
    kept = largest_cluster(np.vstack([body, stray]), 0.015)
    assert len(kept) == 500
    assert np.abs(kept).max() <= 0.03
    # a surface broken in two comparable pieces (a plate seen edge-on) stays whole with a keep fraction
    halves = np.vstack([body[:300], body[300:] + [0.1, 0.0, 0.0], stray])
    assert len(largest_cluster(halves, 0.015)) == 300
    assert len(largest_cluster(halves, 0.015, keep_fraction=0.2)) == 500


def test_completion_fills_the_column_down_to_the_support():
    top = np.array([[0.0, 0.0, 0.05], [0.01, 0.0, 0.05]])
    filled = complete_to_support(top, 0.0, step=0.004, voxel=0.003)
    assert filled[:, 2].min() > 0.0 and filled[:, 2].min() < 0.005
    assert filled[:, 2].max() == pytest.approx(0.05)
    column = filled[np.abs(filled[:, 0]) < 1e-9]
    assert np.all(np.diff(np.sort(column[:, 2])) <= 0.0041)  # no gap in the column


def test_section_grasps_follow_the_support_height():
    robot = load_robot("katana_gripper")
    box = box_surface_points([0.025, 0.035, 0.04], 0.003) + [0.0, 0.0, 0.04]
    low = section_grasps(robot, PointObject.from_points(box))
    high = section_grasps(robot, PointObject.from_points(box + [0, 0, 0.1]), support_z=0.1)
    assert low and len(low) == len(high)
    for a, b in zip(low[:5], high[:5], strict=True):
        assert b.score == pytest.approx(a.score)
        assert b.T[:3, 3] == pytest.approx(a.T[:3, 3] + [0, 0, 0.1])
        assert a.T[:3, 0] == pytest.approx([0, 0, -1])  # top-down
    # the best grasp closes across the box's narrow side (5 cm), not its long one (7 cm)
    assert abs(low[0].T[1, 1]) < 0.2 and low[0].width == pytest.approx(0.05, abs=0.006)


def test_the_method_ranks_by_the_rule_and_its_grasp_lifts():
    ep = Episode.start("katana_gripper", "single", 80000, object_class="box", target="oracle")
    scored = ep.score(method="geometric")
    assert len(scored) > 0 and "fallback" not in scored.diagnostics
    assert scored.priority is not None and np.all(np.diff(scored.priority[scored.order()]) <= 0)
    assert scored.features is not None and np.all(np.isfinite(scored.log_p_cloud))
    T = scored.transform_hand_to_world[scored.order()[0]]
    assert T[:3, 0] @ [0, 0, -1] > np.cos(np.radians(10))  # a top-down approach
    result = ep.plan(method="geometric")
    assert result.status == "ok"
    outcome = ep.execute(mode="floating")
    assert outcome.success, outcome


def test_a_target_without_depth_is_taken_from_its_silhouette_and_lifts():
    ep = Episode.start("wam_barrett", "single", 10000, object_class="ball")  # a dark ball: no valid depth
    assert not ep.observation.point_mask.any()
    result = ep.plan(method="geometric")
    assert result.ok and "fallback" not in result.diagnostics
    depth = result.diagnostics["dark_target"]["assumed_depth_m"]
    assert 0.03 < depth < 0.09  # the ball is 5-8 cm across: as deep as its shadow is wide
    assert ep.execute(mode="floating").success


@pytest.mark.parametrize(("cls", "seed"), [("block", 23), ("upturned_bowl", 9)])
def test_a_dark_targets_prism_is_as_high_as_the_target_read_three_quarters_back(cls, seed):
    ep = Episode.start("wam_barrett", "single", seed, object_class=cls, target="oracle")  # a dark target
    assert not ep.observation.point_mask.any()
    obj = ep.scene.objects[ep.scene.target]
    top = obj.transform_object_to_world[2, 3] + obj.spec.extents[2] / 2  # both stand on their base
    cloud = PreparedCloud.from_observation(ep.observation)
    view = silhouette_prism(cloud, 0.004)
    back = silhouette_prism(cloud, 0.004, plane_fraction=0.75)
    (centre, depth), (points, depth_back) = view, back
    assert depth_back == depth
    assert points[:, 2].max() == pytest.approx(top, abs=0.01)  # the top edge's ray, read near the far side
    assert centre[:, 2].max() > top + 0.015  # read at the centre, the ray is higher by half the depth's rise
    cam = ep.observation.transform_camera_to_world[:3, 3]
    horizontal = (points - cam)[:, :2]
    along = np.linalg.norm(horizontal, axis=1)
    assert np.ptp(along) == pytest.approx(depth, abs=0.03)  # the whole assumed footprint, foot to far side
    with pytest.raises(PlannerInputError, match="plane_fraction"):
        silhouette_prism(cloud, 0.004, plane_fraction=1.5)
    with pytest.raises(PlannerInputError, match="dark_plane_fraction"):
        GeometricConfig(dark_plane_fraction=-0.1)


def test_a_mask_pixel_whose_filtered_twin_lies_on_the_completion_is_the_targets_own():
    """The Katana's completion is made of masked-median points; at the silhouette the denoised cloud (5 x 5 median,
    background included) puts some of the mask's pixels centimetres off the target. ``filtered_twins_near`` marks
    mask pixels only, nearly all of them, among them pixels whose denoised point lies beyond ``target_gap`` of the
    completion (which ``near_target`` alone leaves in the grasp checker)."""
    robot = load_robot("katana_gripper")
    ep = Episode.start("katana_gripper", "single", 1, object_class="block", target="oracle")
    cloud = PreparedCloud.from_observation(ep.observation)
    cfg = GeometricConfig()
    view = complete_target(cloud, robot, cfg)
    assert view.masked_median
    twins = filtered_twins_near(ep.observation, view.completed, cfg)
    mask = ep.observation.point_mask
    assert not twins[~mask].any() and twins[mask].mean() > 0.9
    alone = near_target(cloud.points, view.completed, cfg.target_gap, cfg.target_gap_shape)
    assert (twins & ~alone).any()  # denoised points off the target whose pixels are the target's


def test_without_the_silhouette_a_dark_target_falls_back_to_the_sampler():
    ep = Episode.start("wam_barrett", "single", 10000, object_class="ball")
    scored = ep.score(method=GeometricGrasps(GeometricConfig(dark_targets=False)))
    assert scored.diagnostics["fallback"]["method"] == "paper" and scored.method == "geometric"
    assert scored.diagnostics["fallback"]["rejected"]["no_target"] == 1
    assert len(scored) > 0


def test_the_section_search_budget_is_a_count_taken_level_by_level():
    robot = load_robot("wam_barrett")
    box = PointObject.from_points(box_surface_points([0.025, 0.035, 0.04], 0.003) + [0.0, 0.0, 0.04])
    full, cut = {}, {}
    every = section_grasps(robot, box, report=full)
    assert full["sections_searched"] == full["sections"] >= 12  # one per closing axis at least
    some = section_grasps(robot, box, max_sections=12, report=cut)
    assert cut == {"sections": full["sections"], "sections_searched": 12}
    assert {g.T.tobytes() for g in some} <= {g.T.tobytes() for g in every}
    assert len(section_grasps(robot, box, max_sections=full["sections"])) == len(every)
    with pytest.raises(ValueError, match="max_sections"):
        section_grasps(robot, box, max_sections=0)


def test_the_mirror_about_the_top_recentres_a_half_seen_dome():
    from grasp_opt.methods.geometric import mirror_about_top
    from kinematics.surface_samples import sphere_points

    centre = np.array([0.5, 0.2, 0.0])
    dome = sphere_points(4000) * 0.1
    dome = dome[dome[:, 2] > 0] + centre  # a helmet-like dome of radius 10 cm on the table
    camera = np.array([-0.5, 0.2, 0.8])
    seen = dome[(dome - centre) @ (camera - centre) > 0]  # the half facing the camera (a crude visibility)
    assert np.linalg.norm(seen[:, :2].mean(0) - centre[:2]) > 0.02  # the seen half's centroid is off-centre
    completed = mirror_about_top(seen, camera)
    assert np.linalg.norm(completed[:, :2].mean(0) - centre[:2]) < 0.01
    assert np.ptp(completed[:, 0]) == pytest.approx(0.2, abs=0.01)  # the full 20 cm across, along the view


def test_the_mirror_depth_cap_holds_the_plane_where_nothing_seen_contradicts_a_far_one():
    """A 10 x 10 cm patch seen over its whole depth, everything behind it hidden by a nearer occluder: no plane is
    contradicted, so the far end of the run lies ``reach`` beyond the patch and doubles it; the depth cap holds the
    plane at half the patch's larger extent from its nearest point, so the completion is no deeper than the patch."""
    from grasp_opt.methods.geometric import visibility_mirror

    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # optical axis along world +x
    T[:3, 3] = [0.0, 0.0, 0.5]
    K = np.array([[200.0, 0.0, 88.0], [0.0, 200.0, 72.0], [0.0, 0.0, 1.0]])
    depth = np.full((144, 176), 0.3)  # an occluder 30 cm in front of the camera hides everything behind
    g = np.linspace(0.0, 0.1, 11)
    x, y = np.meshgrid(g, g - 0.05)
    seen = np.c_[1.0 + x.ravel(), y.ravel(), 0.5 + 0.5 * x.ravel()]  # 10 cm deep along the view, 10 cm across
    free, far = visibility_mirror(seen, depth, K, T)
    capped, held = visibility_mirror(seen, depth, K, T, depth_cap=True)
    assert far.violation == 0.0 and not far.capped and far.offset > 1.2
    assert held.capped and held.offset == pytest.approx(1.05, abs=1e-9)
    assert np.ptp(free[:, 0]) > 0.3 and np.ptp(capped[:, 0]) == pytest.approx(0.1, abs=1e-9)


def test_the_visibility_mirror_finds_the_middle_of_a_half_seen_ball():
    """On the simulated sensor's view of a ball (raw points; the denoised ones probe the planes), the plane the
    sensor's free space contradicts least passes within 1.5 cm of the ball's centre along the view, and the
    completion's centroid is at least twice as close to it as the seen points' centroid."""
    from grasp_opt.methods.geometric import visibility_mirror
    from grasp_opt.perception.cloud import denoised_points

    ep = Episode.start("wam_barrett", "single", 10003, object_class="ball", target="oracle")
    obs, truth = ep.observation, ep.truth
    centre = truth.transform_object_to_world[truth.target][:3, 3]
    mask = obs.point_mask
    seen = largest_cluster(obs.points[mask][obs.points[mask][:, 2] > 0.005], 0.015)
    probe = denoised_points(obs)[mask]
    probe = largest_cluster(probe[probe[:, 2] > 0.005], 0.015)
    completed, choice = visibility_mirror(seen, obs.depth, obs.K, obs.transform_camera_to_world, probe)
    assert choice.offset is not None and choice.violation <= 0.15
    assert abs(choice.offset - centre @ choice.view) < 0.015
    err_seen = abs((seen.mean(0) - centre) @ choice.view)
    err_completed = abs((completed.mean(0) - centre) @ choice.view)
    assert err_seen > 0.01 and err_completed < err_seen / 2
    assert len(completed) == 2 * len(seen)
    # the run's mean never lies beyond its far end (the default), which is at least as near the middle (on a run of
    # one plane they coincide)
    _, mean = visibility_mirror(seen, obs.depth, obs.K, obs.transform_camera_to_world, probe, plane="mean")
    assert mean.offset <= choice.offset
    assert abs(choice.offset - centre @ choice.view) <= abs(mean.offset - centre @ mean.view)
    with pytest.raises(PlannerInputError, match="plane"):
        visibility_mirror(seen, obs.depth, obs.K, obs.transform_camera_to_world, probe, plane="middle")
    # points hanging 15 cm above the ball, where the sensor saw through to the table: every mirror is violated
    floating = seen + [0.0, 0.0, 0.15]
    same, refused = visibility_mirror(floating, obs.depth, obs.K, obs.transform_camera_to_world)
    assert refused.offset is None and np.isfinite(refused.violation) and refused.violation > 0.5
    assert np.array_equal(same, floating)


def test_the_least_violated_run_is_the_one_around_the_least():
    from grasp_opt.methods.geometric import least_violated_run

    inf = np.inf
    f = np.array([0.9, 0.30, 0.05, 0.06, 0.04, 0.2, inf, 0.05, 0.9])
    assert least_violated_run(f, 0.02) == (2, 4)  # 0.04 and its neighbours within 0.02; not the far 0.05
    assert least_violated_run(f, 0.0) == (4, 4)
    assert least_violated_run(np.array([inf, 0.1, inf, 0.1]), 0.5) == (1, 1)  # inf breaks the run
    assert least_violated_run(np.zeros(5), 0.0) == (0, 4)


def test_a_fallback_after_unreachable_section_grasps_checks_the_whole_cloud():
    from grasp_opt.methods.clearance import clearance_checker

    ep = Episode.start("katana_gripper", "single", 80000, object_class="box")
    scored = ep.score(method=GeometricGrasps(GeometricConfig(max_ik=0)))  # the rule's grasps: none tried
    assert scored.diagnostics["fallback"]["section_grasps"] > 0 and len(scored) > 0
    ctx = scored.context
    full = clearance_checker(ctx.robot, ctx.cloud.points, ctx.config)
    assert not any(full.check(th, stop_at_first=True).in_collision for th in scored.theta)


def test_denoised_points_are_tried_where_the_raw_ones_admit_no_section_grasp():
    """A box seen end-on by the Katana: the raw range noise spreads it wider than the jaws open, so the rule
    finds nothing on the raw points and the paper's sampler answers; with the retry, the denoised points give
    a top-down grasp (and the diagnostics say so). On the mask's median depths (``masked_median_px`` 9) the rule
    needs no retry."""
    ep = Episode.start("katana_gripper", "single", 80001, object_class="box")
    raw = {"masked_median_px": None}  # the raw depths themselves, not their masked median
    no_retry = GeometricGrasps(GeometricConfig(denoised_retry=False, **raw))
    off = ep.planner().score(ep.observation, seed=1, method=no_retry)
    assert "fallback" in off.diagnostics and off.diagnostics["fallback"]["rejected"]["no_section_grasp"] == 1
    on = ep.planner().score(ep.observation, seed=1, method=GeometricGrasps(GeometricConfig(**raw)))
    assert on.diagnostics.get("denoised_retry") is True and "fallback" not in on.diagnostics
    assert len(on) > 0
    assert np.all(on.transform_hand_to_world[:, 2, 0] < -0.98)  # top-down (IK within 10 degrees of the rule)
    median = GeometricGrasps(GeometricConfig(denoised_retry=False, masked_median_px=9))
    median = ep.planner().score(ep.observation, seed=1, method=median)
    assert median.diagnostics["sections"]["masked_median"] and "fallback" not in median.diagnostics  # no retry needed


def test_the_compiled_completion_equals_extruding_every_copy_and_downsampling():
    from grasp_opt.perception.cloud import voxel_downsample

    rng = np.random.default_rng(3)
    for n, support in ((4000, 0.0), (500, 0.71), (12, -0.2)):
        p = rng.uniform(-0.15, 0.15, (n, 3))
        p[:, 2] = support + 2 * np.abs(p[:, 2])
        p[:2, 2] = support - 0.01  # below the support: no copies
        p = np.vstack([p, p[:50] + 1e-7])  # near duplicates: one point per voxel, the first
        drops = np.arange(0.0, float(p[:, 2].max() - support) + 0.004, 0.004)
        every = np.vstack([q[q[:, 2] > support] for q in (p - [0.0, 0.0, dz] for dz in drops)])
        np.testing.assert_array_equal(complete_to_support(p, support, 0.004, 0.003), voxel_downsample(every, 0.003))


def _standing_disk(radius: float, thickness: float, centre) -> np.ndarray:
    """Points of a disk standing on its edge in the x-z plane (normal y), its two faces and its rim, every 3 mm."""
    s = np.arange(-radius, radius + 1e-9, 0.003)
    u, v = np.meshgrid(s, s)
    inside = u**2 + v**2 <= radius**2
    faces = [
        np.stack([u[inside], np.full(inside.sum(), y), v[inside]], axis=1) for y in (-thickness / 2, thickness / 2)
    ]
    a = np.linspace(0.0, 2 * np.pi, 400)
    rim = np.stack([radius * np.cos(a), np.zeros_like(a), radius * np.sin(a)], axis=1)
    return np.vstack(faces + [rim]) + centre


def test_wall_pinches_close_across_a_standing_disk_and_leave_a_thick_target_alone(katana):
    from grasp_opt.methods.wall_grasps import wall_grasps, wall_normal

    disk = _standing_disk(0.1, 0.012, [0.3, 0.0, 0.102])
    n, thickness = wall_normal(disk)
    assert abs(n[1]) > 0.99 and thickness == pytest.approx(0.012, abs=0.002)
    grasps = wall_grasps(katana, PointObject.from_points(disk), disk, 0.0)
    assert grasps and all(g.kind == "wall" for g in grasps)
    for g in grasps[:10]:
        assert abs(g.T[1, 1]) > 0.95  # the fingers close along the disk's normal
        assert g.T[2, 0] <= 1e-9 and abs(g.T[1, 0]) < 1e-6  # approach from above or level, in the base's plane
    assert [g.score for g in grasps] == sorted(g.score for g in grasps)
    cube = box_surface_points([0.035, 0.035, 0.035], 0.003) + [0.3, 0.0, 0.035]
    report: dict = {}
    assert wall_grasps(katana, PointObject.from_points(cube), cube, 0.0, report=report) == []
    assert report["thickness_m"] > 0.05


def _standing_dish(radius: float, depth: float, centre) -> np.ndarray:
    """Points of a dish standing on its rim in the x-z plane, every 3 mm: a paraboloid sheet 3 mm thick whose rim is
    at y = 0 and whose well reaches ``depth`` towards -y, so its centre of mass lies off the rim's plane."""
    s = np.arange(-radius, radius + 1e-9, 0.003)
    u, v = np.meshgrid(s, s)
    inside = u**2 + v**2 <= radius**2
    y = -depth * (1.0 - (u[inside] ** 2 + v[inside] ** 2) / radius**2)
    sheets = [np.stack([u[inside], y + dy, v[inside]], axis=1) for dy in (-0.0015, 0.0015)]
    return np.vstack(sheets) + centre


def test_a_centred_wall_pinch_holds_a_dish_rim_between_its_fingers_in_the_arms_plane(katana):
    from grasp_opt.methods.wall_grasps import WallGraspConfig, wall_grasps

    dish = _standing_dish(0.1, 0.04, [0.3, 0.0, 0.102])
    obj = PointObject.from_points(dish)
    assert obj.com_world[1] < -0.015  # the well pulls the centre of mass 1.5 cm or more off the rim's plane
    base = katana.transform_base_to_world[:3, 3]

    def off_centre(g) -> float:  # the gripped part's middle across the closing axis, from the hand's (m)
        close, centre = g.T[:3, 1], g.T[:3, 3]
        under = dish[(np.abs(dish[:, 0] - centre[0]) < 0.01) & (dish[:, 2] > dish[:, 2].max() - 0.04)]
        across = (under - centre) @ close
        return abs(across.max() + across.min()) / 2

    plain = [g for g in wall_grasps(katana, obj, dish, 0.0) if g.T[2, 0] < -0.999]  # straight down onto the rim
    assert plain and min(off_centre(g) for g in plain[:5]) > 0.005  # centred on the line through the centre of mass
    grasps = wall_grasps(katana, obj, dish, 0.0, WallGraspConfig(centre_on_grip=True))
    top = [g for g in grasps if g.T[2, 0] < -0.999]
    assert top and all(off_centre(g) < 0.001 for g in top[:5])  # the hand's middle is the gripped part's
    for g in grasps[:20]:
        d, centre = g.T[:3, 0], g.T[:3, 3]
        to = (centre - base)[:2] / np.linalg.norm((centre - base)[:2])
        m = np.array([-to[1], to[0], 0.0])  # normal of the vertical plane through the base and the hand
        assert abs(d @ m) < 1e-3 and abs((centre - base) @ m) < 0.002  # a 5-dof arm's approach stays in its plane


def test_the_wall_order_is_checked():
    with pytest.raises(PlannerInputError, match="wall_order"):
        GeometricConfig(wall_order="last")
    assert GeometricConfig().wall_order == "after"


def test_the_checker_gap_leaves_out_the_target_column_or_only_its_surface():
    # a completed box 10 x 10 cm, 5 cm tall on z = 0; a neighbour 2 cm beside it and a point 10 cm above its top
    completed = box_surface_points((0.05, 0.05, 0.025), 0.005) + [0.0, 0.0, 0.025]
    cloud = np.array(
        [
            [0.0, 0.0, 0.06],  # on the target's top, 1 cm above it: its own (noise)
            [0.07, 0.0, 0.025],  # 2 cm beside its wall, at mid-height: a rack neighbour
            [0.0, 0.0, 0.15],  # 10 cm above its top
            [0.2, 0.0, 0.025],  # far away
        ]
    )
    assert near_target(cloud, completed, 0.03, "column").tolist() == [True, True, True, False]
    assert near_target(cloud, completed, 0.03, "surface").tolist() == [True, True, False, False]
    assert near_target(cloud, completed, 0.015, "surface").tolist() == [True, False, False, False]
    assert not near_target(cloud, np.zeros((0, 3)), 0.03, "surface").any()
    with pytest.raises(PlannerInputError, match="target_gap_shape"):
        GeometricConfig(target_gap_shape="ball")
    with pytest.raises(PlannerInputError, match="shape"):
        near_target(cloud, completed, 0.03, "ball")


def test_capped_heights_bring_a_noise_spike_down_to_its_neighbours_and_leave_the_rest():
    x, y = np.meshgrid(np.arange(0.0, 0.05, 0.005), np.arange(0.0, 0.05, 0.005))
    flat = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.10)])
    spike = flat.copy()
    spike[45, 2] = 0.14  # one range-noise point 4 cm above the top
    capped = capped_heights(spike, 0.75, 0.015)
    assert capped[45, 2] == pytest.approx(0.10) and np.allclose(capped[:, :2], spike[:, :2])
    assert np.allclose(np.delete(capped, 45, 0), np.delete(flat, 45, 0))
    assert np.allclose(capped_heights(spike, 1.0, 0.015), spike)  # the 100% quantile caps nothing
    assert capped_heights(np.empty((0, 3)), 0.75, 0.015).shape == (0, 3)


@pytest.mark.parametrize(
    "field, value", [("top_cap_quantile", 0.0), ("top_cap_quantile", 1.5), ("top_cap_radius", 0.0)]
)
def test_the_top_cap_settings_are_checked(field, value):
    with pytest.raises(PlannerInputError, match=field):
        GeometricConfig(**{field: value})


@pytest.mark.parametrize(
    "field, value", [("position_tolerance", 0.0), ("rotation_tolerance_deg", -1.0), ("position_tolerance", True)]
)
def test_the_ik_tolerances_are_checked(field, value):
    with pytest.raises(PlannerInputError, match=field):
        GeometricConfig(**{field: value})


def test_the_tripod_checks_its_poses_on_its_own_object_and_the_pinches_keep_theirs():
    robot = load_robot("wam_barrett")
    box = box_surface_points([0.1, 0.1, 0.04], 0.004) + [0.0, 0.0, 0.04]  # 20 cm wide: enclosed by the tripod
    spiked = box.copy()
    top = np.flatnonzero(box[:, 2] > 0.079)
    spiked[top[::4], 2] += 0.03  # range noise: a quarter of its top's points 3 cm above it
    plain = section_grasps(robot, PointObject.from_points(spiked))
    same = section_grasps(robot, PointObject.from_points(spiked), tripod_obj=PointObject.from_points(spiked))
    assert [g.score for g in same] == [g.score for g in plain]
    robust = section_grasps(robot, PointObject.from_points(spiked), tripod_obj=PointObject.from_points(box))

    def lowest_tripod_hand(grasps):
        return min(g.T[2, 3] for g in grasps if g.preshape.startswith("tripod"))

    assert lowest_tripod_hand(robust) < lowest_tripod_hand(plain) - 0.02  # the spike no longer holds the hand up
    pinches = [(g.kind, g.T.round(6).tobytes()) for g in plain if not g.preshape.startswith("tripod")]
    assert pinches == [(g.kind, g.T.round(6).tobytes()) for g in robust if not g.preshape.startswith("tripod")]


def test_the_top_cap_scope_is_checked():
    with pytest.raises(PlannerInputError, match="top_cap_scope"):
        GeometricConfig(top_cap_scope="pinch")


def test_the_compiled_selection_finds_the_kth_smallest_with_ties_and_orders_around_it():
    from grasp_opt.methods.geometric import _select

    rng = np.random.default_rng(9)
    for _ in range(300):
        m = int(rng.integers(1, 40))
        values = rng.integers(0, 5, m).astype(float) if rng.random() < 0.5 else rng.normal(size=m)
        buf = np.concatenate([values, rng.normal(size=3)])  # entries past m are not read
        k = int(rng.integers(0, m))
        assert _select(buf, m, k) == np.sort(values)[k]
        assert buf[:k].max(initial=-np.inf) <= buf[k] <= buf[k + 1 : m].min(initial=np.inf)
        assert sorted(buf[:m]) == sorted(values)


def test_capped_heights_equal_each_points_own_quantile_of_its_neighbours():
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(5)
    for _ in range(10):
        n, q = int(rng.integers(5, 600)), float(rng.uniform(0.05, 1.0))
        p = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(-0.05, 0.05, n), rng.normal(0.1, 0.02, n)])
        near = cKDTree(p[:, :2]).query_ball_point(p[:, :2], 0.015)
        expected = p.copy()
        expected[:, 2] = np.minimum(p[:, 2], [np.quantile(p[k, 2], q) for k in near])
        assert np.array_equal(capped_heights(p, q, 0.015), expected)
    on_edges = np.array([[0.0, 0.0, 0.1], [0.015, 0.0, 0.2], [0.0, -0.015, 0.3], [0.03, 0.0, 0.4]])  # radius apart
    near = cKDTree(on_edges[:, :2]).query_ball_point(on_edges[:, :2], 0.015)
    expected = [min(z, np.quantile(on_edges[k, 2], 0.5)) for z, k in zip(on_edges[:, 2], near, strict=True)]
    assert np.array_equal(capped_heights(on_edges, 0.5, 0.015)[:, 2], expected)
    with pytest.raises(ValueError, match="radius"):
        capped_heights(on_edges, 0.75, 0.0)


def test_the_tripods_rows_are_kept_or_bound_and_the_other_rows_are_free():
    """``GeometricConfig.refine_tripod`` and ``tripod_backoff``: each row of the rule says whether a refinement may
    move it (``ScoredGrasps.refinable``: every row, or with ``refine_tripod`` off not the tripod's) and how far it may
    back its hand off (``ScoredGrasps.max_backoff_m``): the tripod's rows the bound, every other row free; a hand
    without a tripod has no kept or bounded row; ``None`` frees every row; ``backoff_scope`` "all" bounds every row,
    "cradle" the tripod's and the section grasps whose contacts do not cradle the body from below."""
    from grasp_opt import GraspPlanner
    from sim.episode import Episode
    from sim.scene import make_scene

    scene = make_scene("single", load_robot("wam_barrett"), seed=2080013, object_class="upturned_bowl")
    obs, _ = scene.observe()
    planner = GraspPlanner(scene.robot)
    rows = planner.score(obs, seed=0, method="geometric")
    assert rows.max_backoff_m.shape == (len(rows),) and len(rows) > 0
    assert set(rows.max_backoff_m.tolist()) <= {0.005, float("inf")}
    assert (rows.max_backoff_m == 0.005).any()  # the dome is wide: the tripod encloses it
    assert rows.refinable.all()
    kept = planner.score(obs, seed=0, method=GeometricGrasps(GeometricConfig(refine_tripod=False)))
    np.testing.assert_array_equal(kept.refinable, kept.max_backoff_m != 0.005)  # the tripod's rows are kept
    free = GeometricGrasps(GeometricConfig(tripod_backoff=None))
    unbounded = planner.score(obs, seed=0, method=free)
    assert np.isinf(unbounded.max_backoff_m).all()
    np.testing.assert_array_equal(unbounded.theta, rows.theta)
    mixed = Episode.start("wam_barrett", "single", seed=2080206, object_class="upturned_bowl", target="segmented")
    m_rows = mixed.score(seed=0, method="geometric")
    assert np.isinf(m_rows.max_backoff_m).any() and (m_rows.max_backoff_m == 0.005).any()  # tripod and others
    everywhere = mixed.score(seed=0, method=GeometricGrasps(GeometricConfig(backoff_scope="all")))
    assert (everywhere.max_backoff_m == 0.005).all()  # every row bounded, and the same rows
    np.testing.assert_array_equal(everywhere.theta, m_rows.theta)
    cradle = mixed.score(seed=0, method=GeometricGrasps(GeometricConfig(backoff_scope="cradle")))
    tripod_bound, cradle_bound = m_rows.max_backoff_m == 0.005, cradle.max_backoff_m == 0.005
    assert (cradle_bound >= tripod_bound).all() and (cradle_bound > tripod_bound).any() and not cradle_bound.all()
    np.testing.assert_array_equal(cradle.theta, m_rows.theta)  # the tripod's, and some enclosures on the dome
    katana = make_scene("single", load_robot("katana_gripper"), seed=4, object_class="block")
    k_rows = GraspPlanner(katana.robot).score(katana.observe()[0], seed=0, method="geometric")
    assert len(k_rows) > 0 and np.isinf(k_rows.max_backoff_m).all() and k_rows.refinable.all()
    with pytest.raises(PlannerInputError, match="tripod_backoff"):
        GeometricConfig(tripod_backoff=-0.01)
    with pytest.raises(PlannerInputError, match="backoff_scope"):
        GeometricConfig(backoff_scope="section")


def test_the_fingers_keep_out_of_what_the_approach_checker_holds():
    """``GeometricConfig.fingers_clear_on_approach``: the rule's rows get a second approach checker with every link,
    fingers included, on the neighbours' points (off, or with no neighbour: none, the planner keeps ``checker``
    alone), and the planner's
    straight approach checks with it: a box where a fingertip passes halfway down the approach blocks the row in
    that checker and not in the finger-less one."""
    from grasp_opt import GraspPlanner
    from sim.scene import make_scene

    scene = make_scene("clutter_kitchen", load_robot("wam_barrett"), seed=4)
    obs, _ = scene.observe()
    planner = GraspPlanner(scene.robot)
    rows = planner.score(obs, seed=0, method="geometric")
    ctx = rows.context
    assert len(rows) > 0 and ctx.approach_checker is not None  # the kitchen's other objects
    assert len(ctx.approach_checker.active_geometry) > len(ctx.checker.active_geometry)  # the fingers' too
    plans = [(th, planner.plan_path(rows, th, seed=0)) for th in rows.theta]
    theta, plan = next((th, p) for th, p in plans if p is not None)
    r = scene.robot
    halfway = plan.theta_pregrasp + 0.5 * (theta - plan.theta_pregrasp)
    box = np.eye(4)
    box[:3, 3] = r.fingertip_positions(halfway)[0]
    ctx.approach_checker.add_box("in_the_way", (0.004, 0.004, 0.004), box)
    assert not ctx.checker.check(halfway).in_collision
    failures: dict[str, int] = {}
    assert planner.plan_path(rows, theta, seed=0, failures=failures) is None
    assert failures == {"fingers_in_neighbour": 1}  # what a no-path reason counts
    ctx.approach_checker = None
    assert planner.plan_path(rows, theta, seed=0) is not None
    off = planner.score(obs, seed=0, method=GeometricGrasps(GeometricConfig(fingers_clear_on_approach=False)))
    assert off.context.approach_checker is None


def test_neighbours_are_the_solid_bodies_away_from_the_target():
    """:func:`neighbours_of`: a block's points beside the target stay, the target's own (within the gap of its
    completion) go, and so do stray points (a body of fewer than three voxels) and points with no voxel near (the
    support band); :func:`neighbour_checker` of none is None."""
    target = box_surface_points(np.array([0.02, 0.02, 0.04]), 0.004) + [0.0, 0.0, 0.04]
    block = box_surface_points(np.array([0.02, 0.02, 0.03]), 0.004) + [0.12, 0.0, 0.03]
    strays = np.array([[0.0, 0.15, 0.05], [0.005, 0.155, 0.05], [-0.2, 0.0, 0.12]])
    support = np.array([[0.0, -0.2, 0.002]])
    points = np.vstack([target, block, strays, support])
    voxels = voxel_downsample(points[points[:, 2] > 0.015], 0.01)
    out = neighbours_of(points[~near_target(points, target, 0.03, "surface")], voxels)
    kept = {tuple(p) for p in np.round(out, 6)}
    assert kept <= {tuple(p) for p in np.round(block, 6)}  # the block's points only
    assert {tuple(p) for p in np.round(block[block[:, 2] > 0.015], 6)} <= kept  # all of them above the band
    assert len(neighbours_of(points, voxels[:0])) == 0
    assert neighbour_checker(load_robot("wam_barrett"), out[:0], None) is None


def test_the_scores_view_leaves_the_neighbours_out_and_refinement_reads_it():
    """``GeometricConfig.score_without_neighbours`` (off by default): on, in a kitchen the rule's rows carry a
    feature index of the cloud less the neighbours (a strict subset of the cloud's), which refinement scores its
    seeds and steps on; off, none."""
    from grasp_opt import GraspPlanner
    from grasp_opt.perception.cloud import CloudIndex
    from grasp_opt.refine.refinement import _rescore
    from sim.scene import make_scene

    scene = make_scene("clutter_kitchen", load_robot("wam_barrett"), seed=4)
    obs, _ = scene.observe()
    planner = GraspPlanner(scene.robot)
    rows = planner.score(obs, seed=0, method=GeometricGrasps(GeometricConfig(score_without_neighbours=True)))
    ctx = rows.context
    assert ctx.score_index is not None and len(ctx.score_index.points) < len(ctx.cloud.index.points)
    kept = {tuple(p) for p in np.round(ctx.score_index.points, 6)}
    full = {tuple(p) for p in np.round(ctx.cloud.index.points, 6)}
    assert kept < full
    theta = rows.theta[0]
    seen = _rescore(ctx, theta)["log_p_cloud"]
    centre = rows.transform_hand_to_world[0][:3, 3]
    far = np.linalg.norm(ctx.cloud.points - centre, axis=1) > 0.3  # nothing of the scene near the hand
    ctx.score_index = CloudIndex(ctx.cloud.points[far], support_z=ctx.cloud.support_z)
    assert _rescore(ctx, theta)["log_p_cloud"] != seen  # refinement scores on the context's score index
    assert planner.score(obs, seed=0, method="geometric").context.score_index is None


def test_open_top_tells_a_bowl_and_a_plate_from_a_box_and_a_ball():
    """:func:`open_top`: a bowl's middle (its floor) lies far below its rim, a plate's too; a box's top and a ball's
    cap are highest over the middle; a target too low or with no points over its middle says no."""
    phi = np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    ring = lambda r, z: np.column_stack([r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)])  # noqa: E731
    disc = np.array([(x, y, 0.005) for x in np.linspace(-0.02, 0.02, 9) for y in np.linspace(-0.02, 0.02, 9)])
    bowl = np.vstack([ring(0.03 + 0.5 * z, z) for z in np.arange(0.005, 0.06, 0.005)] + [disc])
    plate = np.vstack([ring(0.11, 0.02), ring(0.10, 0.015), disc * [4.0, 4.0, 1.0]])
    x, y = np.meshgrid(np.linspace(-0.05, 0.05, 11), np.linspace(-0.03, 0.03, 7))
    box = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.04)])  # its top face
    t, f = (a.ravel() for a in np.meshgrid(np.linspace(0.0, 1.2, 12), phi[::6]))
    ball = np.column_stack([0.04 * np.sin(t) * np.cos(f), 0.04 * np.sin(t) * np.sin(f), 0.04 + 0.04 * np.cos(t)])
    assert open_top(bowl, 0.0) and open_top(plate, 0.0)
    assert not open_top(box, 0.0) and not open_top(ball, 0.0)
    assert not open_top(bowl * [1.0, 1.0, 0.2], 0.0)  # 1.2 cm high: too low to tell
    assert not open_top(ring(0.05, 0.05), 0.0)  # nothing seen over the middle


def test_the_width_slack_keeps_a_pinch_off_sections_its_open_fingers_barely_clear():
    """``section_grasps`` ``width_slack``: the Katana's open fingertips (10.5 cm apart) clear a 9.4 cm section by
    5.5 mm each side: taken with no slack, not with 4.5 mm (the 20 cm side never fits); a 5 cm section keeps every
    grasp; the tripod's enclosures of a wide section are not affected; a negative slack is refused."""
    katana = load_robot("katana_gripper")
    wide = PointObject.from_points(box_surface_points([0.047, 0.1, 0.02], 0.003) + [0.0, 0.0, 0.02])
    plain, slack = section_grasps(katana, wide), section_grasps(katana, wide, width_slack=0.0045)
    assert plain and all(g.width > 0.09 for g in plain[:3])
    assert not [g for g in slack if g.width > 0.09]
    narrow = PointObject.from_points(box_surface_points([0.025, 0.035, 0.04], 0.003) + [0.0, 0.0, 0.04])
    a, b = section_grasps(katana, narrow), section_grasps(katana, narrow, width_slack=0.0045)
    assert a and [g.score for g in a] == [g.score for g in b]
    wam = load_robot("wam_barrett")
    big = PointObject.from_points(box_surface_points([0.1, 0.1, 0.03], 0.004) + [0.0, 0.0, 0.03])
    t0, t1 = section_grasps(wam, big), section_grasps(wam, big, width_slack=0.04)
    tripods = [g.score for g in t0 if g.tripod]
    assert tripods and tripods == [g.score for g in t1 if g.tripod]
    with pytest.raises(ValueError, match="width_slack"):
        section_grasps(katana, narrow, width_slack=-0.001)
    with pytest.raises(PlannerInputError, match="pinch_width_slack"):
        GeometricConfig(pinch_width_slack=-0.001)


def test_the_rim_contact_depth_raises_the_rules_contacts_on_an_open_target_only():
    """``GeometricConfig.rim_contact_depth``: on a bowl (:func:`open_top`) the rule's target contact height becomes
    its top less the depth, so its best grasps close higher; on a block nothing changes; a bad depth is refused."""

    def rows(object_class, seed, depth):
        ep = Episode.start("wam_barrett", "single", seed=seed, object_class=object_class, target="segmented")
        return ep.score(seed=0, method=GeometricGrasps(GeometricConfig(rim_contact_depth=depth)))

    plain, rim = rows("bowl", 2011000, None), rows("bowl", 2011000, 0.015)
    assert rim.diagnostics["sections"]["open_top"] and "open_top" not in plain.diagnostics["sections"]
    assert rim.transform_hand_to_world[0, 2, 3] > plain.transform_hand_to_world[0, 2, 3] + 0.005  # the hand higher
    block, block_rim = rows("block", 4, None), rows("block", 4, 0.015)
    assert not block_rim.diagnostics["sections"]["open_top"]
    np.testing.assert_array_equal(block_rim.theta, block.theta)
    with pytest.raises(PlannerInputError, match="rim_contact_depth"):
        GeometricConfig(rim_contact_depth=0.0)


def test_the_masked_median_filters_a_closed_targets_points_and_leaves_an_open_ones_raw():
    """``GeometricConfig.masked_median_px``: on a block seen by the Katana the rule works on the mask's median depths
    (the diagnostics say so), whose seen top stands nearer the true one than the raw points' do, and its hand comes
    lower (the raw range noise lifts the seen top 2 cm); on a bowl (:func:`open_top` on the raw points) the raw points
    stay, so its grasps are the default's; with the default scope a hand with a tripod (the WAM's) keeps its raw
    points; bad settings are refused."""

    def score(robot, object_class, seed, px, scope="pinch"):
        ep = Episode.start(robot, "single", seed=seed, object_class=object_class, target="segmented")
        cfg = GeometricConfig(masked_median_px=px, masked_median_scope=scope)
        return ep.score(seed=0, method=GeometricGrasps(cfg))

    raw, med = score("katana_gripper", "block", 2014001, None), score("katana_gripper", "block", 2014001, 9)
    assert med.diagnostics["sections"]["masked_median"] and not raw.diagnostics["sections"]["masked_median"]
    assert med.transform_hand_to_world[0, 2, 3] < raw.transform_hand_to_world[0, 2, 3] - 0.01
    ep = Episode.start("katana_gripper", "single", seed=2014001, object_class="block", target="segmented")
    top = ep.truth.transform_object_to_world[ep.truth.target][2, 3] + ep.target.extents[2] / 2
    seen = [np.quantile(p[:, 2], 0.95) for p in (ep.observation.target_points(), masked_median_points(ep.observation))]
    assert abs(seen[1] - top) < abs(seen[0] - top) - 0.005
    bowl, bowl_med = score("wam_barrett", "bowl", 2011000, None), score("wam_barrett", "bowl", 2011000, 9, "all")
    assert not bowl_med.diagnostics["sections"]["masked_median"]
    np.testing.assert_array_equal(bowl_med.theta, bowl.theta)
    assert not score("wam_barrett", "block", 2014001, 9).diagnostics["sections"]["masked_median"]
    assert score("wam_barrett", "block", 2014001, 9, "all").diagnostics["sections"]["masked_median"]
    for bad in (4, 1, True, 9.0):
        with pytest.raises(PlannerInputError, match="masked_median_px"):
            GeometricConfig(masked_median_px=bad)
    with pytest.raises(PlannerInputError, match="masked_median_scope"):
        GeometricConfig(masked_median_scope="tripod")


def test_a_standing_wall_keeps_its_raw_points_and_a_low_block_does_not():
    """The masked median's second exemption (:func:`standing_wall`): a plate standing 15 degrees off vertical is a
    wall the wall pinches take, a 3 cm block lying on the table (thin only vertically) and a 10 cm cube are not."""
    rng = np.random.default_rng(0)
    r, a = np.sqrt(rng.uniform(0, 0.11**2, 3000)), rng.uniform(0, 2 * np.pi, 3000)
    disc = np.c_[r * np.cos(a), np.zeros(3000), r * np.sin(a)] + rng.normal(scale=0.004, size=(3000, 3))
    tilt = np.radians(15.0)  # about x: the disc's normal (y) leaves level by 15 degrees
    rot = np.array([[1, 0, 0], [0, np.cos(tilt), -np.sin(tilt)], [0, np.sin(tilt), np.cos(tilt)]])
    plate = disc @ rot.T + [0.0, 0.0, 0.12]
    cfg = GeometricConfig()
    assert standing_wall(plate, cfg)
    assert not standing_wall(box_surface_points([0.04, 0.03, 0.015], 0.003) + [0.0, 0.0, 0.015], cfg)
    assert not standing_wall(box_surface_points([0.05, 0.05, 0.05], 0.003) + [0.0, 0.0, 0.05], cfg)
    assert not standing_wall(plate, GeometricConfig(wall_grasps=False))


def _yawed(points: np.ndarray, yaw_deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    return points @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T


def test_footprint_axes_and_face_misalignment_read_a_yawed_box():
    """The principal axes of a 6 x 12 cm box turned 20 degrees about z are its sides' directions (the short side's
    first); a closing axis along either side, either sense, is 0 off, one at 45 degrees from both is pi/4 off, one
    10 degrees from the short side 10 degrees; a vertical axis counts 0; fewer than 3 points give the identity."""
    from grasp_opt.methods.section_grasps import face_misalignment, footprint_axes

    box = _yawed(box_surface_points([0.03, 0.06, 0.025], 0.003) + [0.0, 0.0, 0.025], 20.0)
    axes = footprint_axes(box)
    short, long_ = np.radians(20.0), np.radians(110.0)
    assert abs(abs(axes[:, 0] @ [np.cos(short), np.sin(short)]) - 1.0) < 1e-6
    assert abs(abs(axes[:, 1] @ [np.cos(long_), np.sin(long_)]) - 1.0) < 1e-6
    for yaw, off in ((20.0, 0.0), (200.0, 0.0), (110.0, 0.0), (65.0, 45.0), (30.0, 10.0), (10.0, 10.0)):
        c = [np.cos(np.radians(yaw)), np.sin(np.radians(yaw)), 0.0]
        assert abs(face_misalignment(c, axes) - np.radians(off)) < 1e-6, yaw
    assert face_misalignment([0.0, 0.0, 1.0], axes) == 0.0
    assert np.array_equal(footprint_axes(np.zeros((2, 3))), np.eye(2))


def test_the_rectangle_round_what_was_seen_of_a_box_finds_its_faces_where_its_principal_axes_do_not():
    """A 6 x 12 cm box turned 35 degrees, seen only on its top and its two walls facing -y (a camera looking along
    +y), and completed by a mirror about the plane across that view: the least-area rectangle round the seen
    footprint has the box's sides (within the 1 degree step), the completion's principal axes turn towards the view.
    Fewer than 3 points give the identity, and a step out of (0, 45] degrees is refused."""
    from grasp_opt.methods.section_grasps import face_misalignment, footprint_axes, footprint_rectangle_axes

    box = _yawed(box_surface_points([0.03, 0.06, 0.025], 0.003) + [0.0, 0.0, 0.025], 35.0)
    normals_y = box[:, 1] - box[:, 1].mean()
    seen = box[(box[:, 2] > 0.049) | (normals_y < -0.01)]  # the top, and the near half of the walls
    mirrored = np.vstack([seen, seen * [1.0, -1.0, 1.0] + [0.0, 2 * seen[:, 1].max(), 0.0]])
    short = [np.cos(np.radians(35.0)), np.sin(np.radians(35.0)), 0.0]
    rect = footprint_rectangle_axes(seen)
    assert face_misalignment(short, rect) < np.radians(1.0)
    assert abs(rect[:, 0] @ short[:2]) > np.cos(np.radians(1.0))  # the short side's direction first
    assert face_misalignment(short, footprint_axes(mirrored)) > np.radians(10.0)
    assert np.array_equal(footprint_rectangle_axes(np.zeros((2, 3))), np.eye(2))
    with pytest.raises(ValueError, match="step_deg"):
        footprint_rectangle_axes(seen, step_deg=0.0)
    with pytest.raises(PlannerInputError, match="pinch_face_axes is 'pca'; use one of completed, seen_rectangle"):
        GeometricConfig(pinch_face_axes="pca")


def test_the_face_weight_adds_its_cost_to_the_pinches_only():
    """``section_grasps`` ``face_weight``: each of the Katana's pinches of a box turned 20 degrees scores exactly
    its unweighted score plus the weight times its closing axis's angle off the box's sides, so the best closes
    within the 15 degree grid's 5 degrees of a side; the WAM's tripod enclosures keep their scores; a negative
    weight is refused, and GeometricConfig refuses one out of 0..1."""
    from grasp_opt.methods.section_grasps import face_misalignment, footprint_axes

    katana = load_robot("katana_gripper")
    points = _yawed(box_surface_points([0.03, 0.05, 0.025], 0.003) + [0.0, 0.0, 0.025], 20.0)
    box = PointObject.from_points(points)
    axes = footprint_axes(points)
    plain, weighted = section_grasps(katana, box), section_grasps(katana, box, face_weight=0.5)
    assert plain and len(plain) == len(weighted)

    def key(g):
        return round(float(np.degrees(np.arctan2(g.T[1, 1], g.T[0, 1])))), round(float(g.T[2, 3]), 4), g.preshape

    base = {key(g): g.score for g in plain}
    offs = []
    for g in weighted:
        off = face_misalignment(g.T[:3, 1], axes)
        offs.append(off)
        assert abs(g.score - (base[key(g)] + 0.5 * off)) < 1e-9
    assert max(offs) > np.radians(10.0)  # the grid holds axes well off the sides
    assert face_misalignment(weighted[0].T[:3, 1], axes) <= np.radians(5.0) + 1e-9
    wam = load_robot("wam_barrett")
    big = PointObject.from_points(_yawed(box_surface_points([0.1, 0.1, 0.03], 0.004) + [0.0, 0.0, 0.03], 20.0))
    t0, t1 = section_grasps(wam, big), section_grasps(wam, big, face_weight=0.5)
    tripods = [g.score for g in t0 if g.tripod]
    assert tripods and tripods == [g.score for g in t1 if g.tripod]
    with pytest.raises(ValueError, match="face_weight"):
        section_grasps(katana, box, face_weight=-0.1)
    for bad in (-0.01, 1.5, float("nan"), True):
        with pytest.raises(PlannerInputError, match="pinch_face_weight"):
            GeometricConfig(pinch_face_weight=bad)


def test_open_top_takes_a_least_height():
    """``open_top(..., min_height=...)``: a bowl squashed to 1.2 cm is too low to tell by default, open at any."""
    phi = np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    ring = lambda r, z: np.column_stack([r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)])  # noqa: E731
    disc = np.array([(x, y, 0.005) for x in np.linspace(-0.02, 0.02, 9) for y in np.linspace(-0.02, 0.02, 9)])
    low = np.vstack([ring(0.03 + 0.5 * z, z) for z in np.arange(0.005, 0.06, 0.005)] + [disc]) * [1.0, 1.0, 0.2]
    assert not open_top(low, 0.0) and open_top(low, 0.0, min_height=0.0)


def test_complete_target_is_the_completion_the_rule_searches():
    """:func:`complete_target` gives the completion ``geometric`` plans on: the same masked-median choice and mirror
    plane as the plan's diagnostics, a completion standing on the support, the seen points among the rule's."""
    ep = Episode.start("katana_gripper", "single", 2002001, object_class="block")
    scored = ep.score(method="geometric")
    view = complete_target(scored.context.cloud, ep.scene.robot, GeometricConfig())
    assert view.masked_median == scored.diagnostics["sections"]["masked_median"]
    assert view.mirror is not None and view.mirror.offset == scored.diagnostics["mirror"]["offset_m"]
    assert view.completed[:, 2].min() >= view.base and len(view.rule_points) >= len(view.seen)
    assert view.silhouette is None and view.mirrored


def test_open_top_filtered_keeps_the_median_on_a_low_box_whose_raw_noise_looks_open():
    """A Katana validation block whose raw range noise reads as an open top (its seen top spreads over 2 cm): with
    ``open_top_filtered`` off its raw points are kept, with it on the masked median's points are used (they are not
    open), and the completion's top comes down towards the true one; a bowl keeps its raw points either way."""
    from sim.ideal_grasps import object_surface

    ep = Episode.start("katana_gripper", "single", 2017002, object_class="block")
    cloud = ep.score(method="geometric").context.cloud
    raw = complete_target(cloud, ep.scene.robot, GeometricConfig(open_top_filtered=False))
    filtered = complete_target(cloud, ep.scene.robot, GeometricConfig(open_top_filtered=True))
    assert not raw.masked_median and filtered.masked_median
    top = object_surface(ep.scene).points_world[:, 2].max()
    assert abs(filtered.completed[:, 2].max() - top) < abs(raw.completed[:, 2].max() - top) - 0.005
    bowl = Episode.start("katana_gripper", "single", 2016000, object_class="bowl")
    cloud = bowl.score(method="geometric").context.cloud
    assert not complete_target(cloud, bowl.scene.robot, GeometricConfig(open_top_filtered=True)).masked_median
