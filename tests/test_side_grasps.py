"""Side grasps (grasp_opt.methods.side_grasps): level and tilted approaches across the object's section."""

from __future__ import annotations

import numpy as np
import pytest

from grasp_opt.errors import PlannerInputError
from grasp_opt.methods.geometric import GeometricConfig, GeometricSide
from grasp_opt.methods.section_grasps import PointObject
from grasp_opt.methods.side_grasps import side_grasps
from kinematics import load_robot
from kinematics.surface_samples import box_surface_points


def _tall_box(support_z: float = 0.0) -> PointObject:
    """A 6 x 6 x 20 cm box standing on the support at (0.5, 0, support_z) (world, m)."""
    return PointObject.from_points(box_surface_points([0.03, 0.03, 0.10], 0.003) + [0.5, 0.0, 0.10 + support_z])


def test_a_tall_box_is_taken_level_round_its_middle():
    robot = load_robot("wam_barrett")
    obj = _tall_box()
    report: dict = {}
    grasps = side_grasps(robot, obj, report=report)
    assert grasps and report["side_sections"] > 0
    assert all(g.kind == "side" for g in grasps)
    assert np.all(np.diff([g.score for g in grasps]) >= 0)  # best first
    best = grasps[0]
    assert abs(best.T[2, 0]) < 1e-9 and abs(best.T[2, 1]) < 1e-9  # approach and closing level
    assert best.T[:3, 2] @ [0, 0, 1] == pytest.approx(1.0) or best.T[:3, 2] @ [0, 0, 1] == pytest.approx(-1.0)
    assert best.width == pytest.approx(0.06, abs=0.007)  # across the box, not along a diagonal
    assert best.contact_height == pytest.approx(0.10, abs=0.02)  # round the centre of mass
    assert best.torque_arm <= 0.031  # the contacts on the box (half of it deep along the approach)
    # the hand stays outside the box: its centre is back along the approach from the box's face
    centre = best.T[:3, 3]
    assert np.abs(centre[:2] - [0.5, 0.0]).max() > 0.03


def test_the_support_height_shifts_the_grasps():
    robot = load_robot("wam_barrett")
    low, high = side_grasps(robot, _tall_box()), side_grasps(robot, _tall_box(0.1), support_z=0.1)
    assert low and len(low) == len(high)
    for a, b in zip(low[:5], high[:5], strict=True):
        assert b.score == pytest.approx(a.score)
        assert b.T[:3, 3] == pytest.approx(a.T[:3, 3] + [0, 0, 0.1])


def test_a_flat_object_has_no_level_grasp():
    robot = load_robot("wam_barrett")
    flat = PointObject.from_points(box_surface_points([0.04, 0.05, 0.008], 0.003) + [0.5, 0.0, 0.008])
    assert side_grasps(robot, flat) == []


def test_a_vertical_plane_arm_approaches_in_the_plane_through_its_base():
    robot = load_robot("katana_gripper")
    obj = _tall_box()
    grasps = side_grasps(robot, obj, side_weight=0.05)
    base = robot.transform_base_to_world[:3, 3]
    radial = np.array([0.5 - base[0], 0.0 - base[1], 0.0])
    normal = np.cross(radial / np.linalg.norm(radial), [0.0, 0.0, 1.0])
    assert grasps
    for g in grasps:
        assert abs(g.T[:3, 0] @ normal) < 1e-9  # the approach in the vertical plane through the base
        assert g.T[:3, 0] @ radial > 0  # reaching away from the base
        assert g.score >= 0.05  # the side weight is added


def test_the_side_mode_is_checked():
    with pytest.raises(PlannerInputError, match="side"):
        GeometricConfig(side="sideways")
    assert GeometricConfig().side == "fallback" and GeometricSide().config.side == "merge"
