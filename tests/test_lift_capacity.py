"""The lift test of geometric's grasps (grasp_opt.methods.section_grasps.lift_capacity): contacts on a surface facing
up more steeply than the friction angle cannot carry the object up."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps
from grasp_opt.methods.section_grasps import PointObject, _surface_normal, lift_capacity, lift_normal, section_grasps
from kinematics import load_robot


def _normal(elevation_rad: float, azimuth_rad: float = 0.0) -> np.ndarray:
    c = np.cos(elevation_rad)
    return np.array([c * np.cos(azimuth_rad), c * np.sin(azimuth_rad), np.sin(elevation_rad)])


def test_the_capacity_is_friction_times_the_level_part_less_the_rise_per_contact():
    mu = 0.5
    assert lift_capacity(np.array([_normal(0.0), _normal(0.0, np.pi)]), mu) == pytest.approx(2 * mu)  # walls
    # one contact: mu cos(phi) - sin(phi), symbolic against the sum the function takes
    for phi in np.radians([-30.0, 0.0, 10.0, 26.0, 27.0, 45.0, 80.0]):
        assert lift_capacity(_normal(phi)[None], mu) == pytest.approx(mu * np.cos(phi) - np.sin(phi))
    # it changes sign at the friction angle, atan(mu)
    phi0 = np.arctan(mu)
    assert lift_capacity(_normal(phi0 - 1e-3)[None], mu) > 0 > lift_capacity(_normal(phi0 + 1e-3)[None], mu)
    # a surface facing down (an underside) carries more than a wall
    assert lift_capacity(_normal(-0.3)[None], mu) > mu
    # the azimuth does not matter, only the elevation
    assert lift_capacity(_normal(0.2, 1.0)[None], mu) == pytest.approx(lift_capacity(_normal(0.2, -2.0)[None], mu))


def _cone_points(r_bottom: float, r_top: float, height: float, step: float = 0.003) -> np.ndarray:
    """A solid truncated cone's surface samples standing on z = 0 at (0.5, 0) (world, m): side and top."""
    pts = []
    for z in np.arange(0.0, height + 1e-9, step):
        r = r_bottom + (r_top - r_bottom) * z / height
        n = max(8, int(2 * np.pi * r / step))
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        pts.append(np.stack([r * np.cos(a), r * np.sin(a), np.full(n, z)], axis=1))
    for r in np.arange(0.0, r_top + 1e-9, step):
        n = max(1, int(2 * np.pi * r / step))
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        pts.append(np.stack([r * np.cos(a), r * np.sin(a), np.full(n, height)], axis=1))
    return np.vstack(pts) + [0.5, 0.0, 0.0]


def test_a_cylinder_keeps_its_grasps_and_a_steep_cone_loses_them():
    robot = load_robot("wam_barrett")
    mu = GeometricConfig().friction
    cylinder = section_grasps(robot, PointObject.from_points(_cone_points(0.035, 0.035, 0.08)), mu)
    assert cylinder
    assert all(g.lift_capacity(mu) > 0 for g in cylinder[:10])  # level normals: about mu per contact
    # a cone whose wall rises 45 degrees: every top-down squeeze of its wall pushes it down
    cone = section_grasps(robot, PointObject.from_points(_cone_points(0.07, 0.01, 0.06)), mu)
    on_wall = [g for g in cone if g.contact_height > 0.01]
    assert on_wall
    assert all(g.lift_capacity(mu) <= 0 for g in on_wall)


def test_the_method_drops_the_grasps_the_test_rejects_and_says_how_many():
    method = GeometricGrasps()
    robot = load_robot("wam_barrett")
    cone = section_grasps(robot, PointObject.from_points(_cone_points(0.07, 0.01, 0.06)), 0.5)
    report: dict = {}
    kept = method._lift_test(cone, report, "lift_rejected")
    assert report["lift_rejected"] == len(cone) - len(kept) > 0
    assert all(g.lift_capacity(0.5) > 0 for g in kept)
    off = GeometricGrasps(GeometricConfig(lift_test=False))
    report = {}
    assert off._lift_test(cone, report, "lift_rejected") == cone and report == {}


def test_a_fingertip_on_a_box_top_edge_presses_on_the_wall_below_it():
    # a 6 x 6 x 6 cm box completed down to the support (filled, 3 mm grid), a finger touching its top edge from
    # outside: the samples round the edge hold both faces (their normal is ill-defined); the face below is a wall
    g = np.arange(-0.03, 0.03 + 1e-9, 0.003)
    X, Y, Z = np.meshgrid(g, g, g + 0.03, indexing="ij")
    box = PointObject.from_points(np.stack([X.ravel() + 0.5, Y.ravel(), Z.ravel()], axis=1))
    contact = np.array([0.53, 0.0, 0.06])
    finger = contact + [0.002, 0.0, 0.001]
    assert abs(_surface_normal(box, contact, finger)[2]) > 0.3  # neither the top's nor the wall's
    n = lift_normal(box, contact, finger)
    assert n == pytest.approx([1.0, 0.0, 0.0], abs=0.05)
    # on the dome-like cone the profile and the samples agree: the surface rises
    cone = PointObject.from_points(_cone_points(0.07, 0.01, 0.06))
    c = np.array([0.5 + 0.07 - 0.06 * 0.02 / 0.06 * 1.0, 0.0, 0.02])
    _, i = cone.tree.query(c)
    c = cone.points_world[i]
    n = lift_normal(cone, c, c + [0.003, 0.0, 0.003])
    assert np.degrees(np.arcsin(n[2])) == pytest.approx(45.0, abs=8.0)


def test_the_least_capacity_is_checked():
    with pytest.raises(PlannerInputError, match="min_lift_capacity"):
        GeometricConfig(min_lift_capacity=float("nan"))
