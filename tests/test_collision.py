"""Collision/distance against obstacles and point clouds, checked against brute-force geometry."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from kinematics import CollisionChecker, InputError


def _point_to_geometry(p_local: np.ndarray, geom) -> float:
    """Signed distance of a point (in the geometry's frame) to a coal primitive, computed by hand."""
    if isinstance(geom, coal.Sphere):
        return np.linalg.norm(p_local) - geom.radius
    if isinstance(geom, coal.Capsule):
        z = np.clip(p_local[2], -geom.halfLength, geom.halfLength)
        return np.linalg.norm(p_local - [0, 0, z]) - geom.radius
    if isinstance(geom, coal.Cylinder):
        r = np.hypot(p_local[0], p_local[1])
        dr, dz = r - geom.radius, abs(p_local[2]) - geom.halfLength
        return np.hypot(max(dr, 0), max(dz, 0)) + min(max(dr, dz), 0)
    if isinstance(geom, coal.Box):
        q = np.abs(p_local) - geom.halfSide
        return np.linalg.norm(np.maximum(q, 0)) + min(q.max(), 0)
    raise TypeError(type(geom))


def _brute_force_distance(robot, theta, point, active) -> float:
    poses = robot.geometry_poses(theta)
    best = np.inf
    for i in active:
        g = robot.geom_model.geometryObjects[i]
        T = poses[i]
        best = min(best, _point_to_geometry(T[:3, :3].T @ (point - T[:3, 3]), g.geometry))
    return best


def test_point_cloud_collision_agrees_with_brute_force(robot):
    rng = np.random.default_rng(0)
    theta = robot.theta_home
    margin, res = 0.01, 0.002
    poses = robot.geometry_poses(theta)
    checked = {True: 0, False: 0}
    active = CollisionChecker(robot).active_geometry
    assert all(robot.geom_model.geometryObjects[i].parentJoint != 0 for i in active)  # base left out
    for _ in range(100):
        p = poses[rng.integers(len(poses)), :3, 3] + rng.normal(scale=0.04, size=3)
        d = _brute_force_distance(robot, theta, p, active)
        if abs(d - margin) < 3 * res:
            continue  # within a voxel of the margin: either answer is right
        cc = CollisionChecker(robot, margin=margin)
        cc.add_point_cloud("cloud", p[None], resolution=res)
        rep = cc.check(theta, compute_distance=True)
        assert rep.in_collision == (d < margin), (p, d, rep)
        assert rep.min_distance == pytest.approx(d, abs=2 * res)
        checked[d < margin] += 1
    assert checked[True] > 3 and checked[False] > 3


def test_fingers_can_be_left_out(robot):
    theta = robot.theta_home
    tip = robot.fingertip_positions(theta)[0]
    for include, expected in ((True, True), (False, False)):
        cc = CollisionChecker(robot, margin=0.005, include_fingers=include)
        cc.add_point_cloud("cloud", tip[None] + 0.0, resolution=0.002)
        rep = cc.check(theta)
        assert rep.in_collision == expected
        if expected:
            assert all(pair[1] == "cloud" for pair in rep.pairs)


def test_table_box_collision_and_reported_pairs(robot):
    theta = robot.theta_home
    hand = robot.hand_pose(theta)[:3, 3]
    cc = CollisionChecker(robot)
    T = np.eye(4)
    T[:3, 3] = [hand[0], hand[1], hand[2] - 0.5]
    cc.add_box("table", [0.3, 0.3, 0.02], T)
    assert not cc.check(theta).in_collision
    T[2, 3] = hand[2]  # the table slab passes through the hand centre
    cc.add_box("table", [0.3, 0.3, 0.02], T)
    rep = cc.check(theta, compute_distance=True)
    assert rep.in_collision and rep.min_distance < 0
    assert {p[1] for p in rep.pairs} == {"table"}
    assert all(p[0] in robot.geometry_names for p in rep.pairs)


def test_convex_obstacle_matches_box(robot):
    theta = robot.theta_home
    hand = robot.hand_pose(theta)[:3, 3]
    T = np.eye(4)
    T[:3, 3] = hand + [0, 0, 0.0]
    h = np.array([0.05, 0.05, 0.05])
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    a, b = CollisionChecker(robot), CollisionChecker(robot)
    a.add_box("o", h, T)
    b.add_convex("o", corners, T)
    ra, rb = a.check(theta, compute_distance=True), b.check(theta, compute_distance=True)
    assert ra.in_collision == rb.in_collision
    assert ra.min_distance == pytest.approx(rb.min_distance, abs=1e-6)


def test_self_collision_filters_adjacent_links(robot):
    cc = CollisionChecker(robot)
    parents = robot.model.parents
    gobj = robot.geom_model.geometryObjects
    for i, j in cc.self_pairs:
        ji, jj = gobj[i].parentJoint, gobj[j].parentJoint
        assert ji != jj and parents[ji] != jj and parents[jj] != ji
    assert not cc.check_self(robot.theta_home).in_collision


def test_bad_inputs(robot):
    with pytest.raises(InputError, match="margin"):
        CollisionChecker(robot, margin=-1)
    cc = CollisionChecker(robot)
    with pytest.raises(InputError, match="points_world"):
        cc.add_point_cloud("c", np.array([[0, 0, np.nan]]))
    with pytest.raises(InputError, match="points_world"):
        cc.add_point_cloud("c", np.zeros((0, 3)))
    with pytest.raises(InputError, match="link_margins"):
        CollisionChecker(robot, link_margins={"nope": 0.1})
