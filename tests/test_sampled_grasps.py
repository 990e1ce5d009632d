"""The calibration's independent best-case source (sim.sampled_grasps): surface normals, reproducible and
collision-free candidates, antipodal pairs inside the friction cone, the floating plan at the candidate, a block
lifted by the best of 8, the benchmark's exclusion by part, and the grasp families (a bowl's lip pinched, side
approaches to a tall boot, the family mix)."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics.surface_samples import geometry_surface_points
from sim.errors import SimError
from sim.objects import Primitive
from sim.sampled_grasps import (
    GraspSampler,
    SamplingConfig,
    best_of_n,
    floating_plan,
    sample_grasps,
    surface_samples,
)
from sim.scene import make_scene


@pytest.fixture(scope="module")
def block_scene(wam):
    return make_scene("single", wam, seed=3, object_class="block")


@pytest.fixture(scope="module")
def block_grasps(block_scene):
    return sample_grasps(block_scene, 8, seed=0)


def _with_parts(parts):
    """An ObjectSpec-like object carrying only the parts (surface_samples reads nothing else)."""

    class _Spec:
        pass

    s = _Spec()
    s.parts = parts
    return s


def test_surface_normals_point_outwards_and_inner_faces_are_dropped():
    # two overlapping boxes: the samples of each inside the other are gone, every normal points away from the
    # union's interior (a step inwards along -n lands inside a part)
    parts = [Primitive("box", (0.03, 0.02, 0.02)), Primitive("box", (0.02, 0.02, 0.04), (0.04, 0.0, 0.0))]
    s = surface_samples(_with_parts(parts), np.eye(4), step=0.004)
    assert np.allclose(np.linalg.norm(s.normals, axis=1), 1.0)
    inside_a = np.all(np.abs(s.points) < np.array([0.03, 0.02, 0.02]) - 1e-3, axis=1)
    inside_b = np.all(np.abs(s.points - [0.04, 0.0, 0.0]) < np.array([0.02, 0.02, 0.04]) - 1e-3, axis=1)
    assert not (inside_a | inside_b).any()
    inward = s.points - 0.002 * s.normals
    a = np.all(np.abs(inward) <= np.array([0.03, 0.02, 0.02]), axis=1)
    b = np.all(np.abs(inward - [0.04, 0.0, 0.0]) <= np.array([0.02, 0.02, 0.04]), axis=1)
    assert (a | b).mean() > 0.97  # edge and corner samples may take a neighbouring face's normal
    ball = surface_samples(_with_parts([Primitive("sphere", (0.03,), (0.1, 0.0, 0.0))]), np.eye(4))
    assert np.allclose(ball.normals, (ball.points - [0.1, 0.0, 0.0]) / 0.03, atol=1e-9)


def test_candidates_are_deterministic_with_the_seed(block_scene, block_grasps):
    again = sample_grasps(block_scene, 8, seed=0)
    assert len(block_grasps.grasps) == len(again.grasps) == 8
    for g, h in zip(block_grasps.grasps, again.grasps, strict=True):
        assert np.array_equal(g.transform_hand_to_world, h.transform_hand_to_world)
        assert np.array_equal(g.hand, h.hand) and g.draw == h.draw
    other = sample_grasps(block_scene, 8, seed=1)
    assert not np.allclose(other.grasps[0].transform_hand_to_world, block_grasps.grasps[0].transform_hand_to_world)


def test_every_candidate_clears_the_table_at_the_pre_grasp(block_scene, block_grasps):
    # an independent check: the hand's collision geometry sampled into points at the floating plan's pre-grasp
    # (the plan the harness executes), every point above the table top
    robot = block_scene.robot
    meta = robot.metadata
    hand_bodies = {meta.hand_root_body, *meta.finger_bodies}
    idx = [i for i, b in enumerate(robot.geometry_bodies) if b in hand_bodies]
    gobj = robot.geom_model.geometryObjects
    local = {i: geometry_surface_points(gobj[i].geometry, 0.004) for i in idx}
    for g in block_grasps.grasps:
        virtual, plan = floating_plan(block_scene, g)
        T_pre = virtual.robot.hand_pose(plan.theta_pregrasp)
        assert np.allclose(T_pre, meta.transform_pregrasp_to_world(g.transform_hand_to_world), atol=1e-5)
        assert np.allclose(plan.transform_hand_to_world, g.transform_hand_to_world, atol=1e-9)
        poses = virtual.robot.geometry_poses(plan.theta_pregrasp)
        z = np.concatenate([(local[i] @ poses[i][:3, :3].T + poses[i][:3, 3])[:, 2] for i in idx])
        assert z.min() > 0.0, (g.draw, z.min())
        # and at the grasp: no hand point below the table top either
        poses = virtual.robot.geometry_poses(plan.theta)
        z = np.concatenate([(local[i] @ poses[i][:3, :3].T + poses[i][:3, 3])[:, 2] for i in idx])
        assert z.min() > 0.0, (g.draw, z.min())


def test_antipodal_pairs_oppose_within_the_friction_cone(block_scene):
    sampler = GraspSampler(block_scene)
    grasps = sampler.sample(12, seed=2).grasps
    pairs = [g for g in grasps if g.kind == "antipodal"]
    assert pairs, "a BarrettHand samples pinches too"
    cos_c = np.cos(np.arctan(sampler.friction))
    for g in pairs:
        p1, p2 = g.contacts
        n1, n2 = g.normals
        d = (p2 - p1) / np.linalg.norm(p2 - p1)
        assert n1 @ -d >= cos_c - 1e-9 and n2 @ d >= cos_c - 1e-9
        assert g.width < sampler.table.max_opening
        # the closing axis runs along the pair, the hand centre on the line through the pair's middle
        T = g.transform_hand_to_world
        assert abs(abs(T[:3, 1] @ d) - 1.0) < 1e-9
        off = 0.5 * (p1 + p2) - T[:3, 3]
        assert np.linalg.norm(off - (off @ T[:3, 0]) * T[:3, 0]) < 1e-9
        assert T[2, 0] <= 0.0  # never from below


def test_best_of_8_lifts_a_block_in_floating_mode(block_scene):
    res = best_of_n(block_scene, n=8, seed=0, arm=False)
    assert len(res.floating) == 8
    assert res.floating_success, [o.failure_reason for o in res.floating]
    assert res.floating_failure() is None
    assert res.arm is None and res.arm_failure() == "no_arm_plan"


def test_the_benchmark_excludes_by_part_for_the_sampled_source():
    from benchmarks.harness_calibration import aggregate

    def row(cls, seed, mode, success, part_width, min_width):
        return {
            "class": cls,
            "seed": seed,
            "mode": mode,
            "success": success,
            "robust_success": success,
            "strict_success": success,
            "failure_reason": None if success else "not_lifted",
            "min_width": min_width,
            "min_part_width": part_width,
            "max_opening": 0.1,
            "weight": 1.0,
            "friction_grip": 10.0,
            "too_wide": min_width > 0.1,
            "no_part_fits": part_width > 0.1,
            "too_heavy": False,
        }

    rows = []
    for seed in range(3):
        for mode in ("floating", "arm"):
            rows.append(row("ring", seed, mode, False, 0.03, 0.4))  # wide, but its wire fits: counts
            rows.append(row("slab", seed, mode, False, 0.13, 0.13))  # no part fits: excluded
            rows.append(row("cube", seed, mode, True, 0.05, 0.05))
    agg = aggregate(rows, ["ring", "slab", "cube"], ("floating", "arm"), "sampled")
    assert set(agg["excluded"]) == {"slab"} and "no part fits" in agg["excluded"]["slab"]
    assert agg["overall"]["floating"]["trials"] == 6 and agg["overall"]["floating"]["success_rate"] == 0.5
    rule = aggregate(rows, ["ring", "slab", "cube"], ("floating", "arm"), "rule")
    assert set(rule["excluded"]) == {"ring", "slab"}  # the rule's exclusion by the whole object's width


# ---------------------------------------------------------------------------- grasp families
def _only(family):
    return SamplingConfig(families=((family, 1.0),))


@pytest.mark.parametrize("robot_name", ["wam_barrett", "katana_gripper"])
def test_a_bowls_lip_gives_rim_pinches_with_their_contacts_on_the_lip(robot_name, request):
    robot = request.getfixturevalue("wam" if robot_name == "wam_barrett" else "katana")
    scene = make_scene("single", robot, seed=2000, object_class="bowl")
    sampler = GraspSampler(scene, _only("rim_pinch"))
    got = sampler.sample(6, seed=0)
    assert got.by_family() == {"rim_pinch": 6}, got.rejected
    # ground truth independent of the sampler's own pool: the lip is the top of the wall tiles (the bowl's
    # highest points, at the largest radius from its axis); a pair across the 8 mm wall sits there
    obj = scene.objects[scene.target]
    T = obj.transform_object_to_world
    pts = np.vstack([p.object_points() for p in obj.spec.parts]) @ T[:3, :3].T + T[:3, 3]  # the parts' corners
    top = pts[:, 2].max()
    axis = T[:2, 3]
    rim_radius = np.linalg.norm(pts[:, :2] - axis, axis=1).max()
    cos_c = np.cos(np.arctan(sampler.friction))
    for g in got.grasps:
        assert g.kind == "antipodal" and g.family == "rim_pinch" and g.params["family"] == "rim_pinch"
        assert g.width <= sampler.cfg.rim_max_width
        p1, p2 = g.contacts
        assert min(p1[2], p2[2]) > top - 0.03, (g.draw, p1, p2, top)  # within 3 cm of the lip
        r = np.linalg.norm(g.contacts[:, :2] - axis, axis=1)
        assert r.min() > rim_radius - 0.04, (r, rim_radius)  # on the wall's top, not across the floor
        d = (p2 - p1) / np.linalg.norm(p2 - p1)
        assert g.normals[0] @ -d >= cos_c - 1e-9 and g.normals[1] @ d >= cos_c - 1e-9
        # the fingertips straddle the wall: the pair no more than rim_tip_band behind the closing tips
        t = sampler.table
        u_w = float(np.interp(g.width, t.tip_gap[::-1], t.u[::-1]))
        x_hi = float(np.interp(u_w, t.u, t.tip_depth)) - t.fingertip_radius
        assert x_hi - sampler.cfg.rim_tip_band - 1e-9 <= g.params["depth"] <= x_hi + 1e-9
        assert sampler.reject(g) == ""
    if robot_name == "wam_barrett":  # two fingers side by side against the thumb, the narrowest pre-shape
        g = got.grasps[0]
        assert g.hand[0] == 0.0 and np.allclose(g.hand[1:], sampler.ranges[1][1])


@pytest.mark.parametrize("robot_name", ["wam_barrett", "katana_gripper"])
def test_side_grasps_approach_within_the_band_of_horizontal(robot_name, request):
    robot = request.getfixturevalue("wam" if robot_name == "wam_barrett" else "katana")
    scene = make_scene("single", robot, seed=9000, object_class="ski_boot")  # a tall object
    sampler = GraspSampler(scene, _only("side"))
    got = sampler.sample(6, seed=0)
    assert got.by_family() == {"side": 6}, got.rejected
    for g in got.grasps:
        tilt = np.degrees(np.arccos(np.clip(-g.transform_hand_to_world[2, 0], -1.0, 1.0)))
        assert 90.0 - sampler.cfg.side_band_deg - 1e-6 <= tilt <= 90.0 + 1e-6, tilt
        assert abs(tilt - g.params["tilt_deg"]) < 1e-6
        if g.kind == "antipodal":
            assert abs(g.transform_hand_to_world[:3, 0] @ g.transform_hand_to_world[:3, 1]) < 1e-9
        assert sampler.reject(g) == ""


def test_the_family_mix_splits_the_candidates_and_a_missing_family_leaves_its_share(block_scene):
    from sim.sampled_grasps import family_shares

    assert family_shares(16, (("enclose", 0.5), ("rim_pinch", 0.25), ("side", 0.25))) == [
        ("enclose", 8),
        ("rim_pinch", 4),
        ("side", 4),
    ]
    assert family_shares(5, (("enclose", 1.0), ("rim_pinch", 0.0), ("side", 1.0))) == [("enclose", 3), ("side", 2)]
    # a block has no wall thin enough for a rim pinch: its share goes to the families that find candidates
    got = sample_grasps(block_scene, 8, seed=0, config=SamplingConfig(families=(("rim_pinch", 0.5), ("side", 0.5))))
    assert len(got.grasps) == 8 and "rim_pinch" not in got.by_family()
    assert got.family_draws["rim_pinch"] == 4 * SamplingConfig().max_draws_per_candidate
    assert [g.draw for g in got.grasps] == sorted(g.draw for g in got.grasps)
    with pytest.raises(SimError, match="families"):
        SamplingConfig(families=(("wrap", 1.0),)).validate()
    with pytest.raises(SimError, match="weights"):
        SamplingConfig(families=(("side", 0.0),)).validate()
