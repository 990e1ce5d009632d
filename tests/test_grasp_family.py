"""The executed grasp's family (sim.grasp_family): synthetic closed hands on real objects' true surfaces."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sim.grasp_family import GRASP_FAMILIES, SIDE_TILT_DEG, classify_grasp
from sim.objects import Primitive, finish_object, make_object
from sim.sampled_grasps import FAMILIES, surface_samples

DOWN = np.array([0.0, 0.0, -1.0])


def _hand(approach, closing, origin) -> np.ndarray:
    """A hand pose (4x4, world): columns approach, closing, lateral (approach x closing), at ``origin``."""
    a = np.asarray(approach, float) / np.linalg.norm(approach)
    y = np.asarray(closing, float) / np.linalg.norm(closing)
    T = np.eye(4)
    T[:3, :3] = np.c_[a, y, np.cross(a, y)]
    T[:3, 3] = origin
    return T


def _pose(z: float, R=None) -> np.ndarray:
    """The object frame ``z`` above the table top, rotated by ``R`` (none: upright)."""
    T = np.eye(4)
    T[:3, :3] = np.eye(3) if R is None else R
    T[2, 3] = z
    return T


def _surface(spec, T) -> np.ndarray:
    return surface_samples(spec, T, 0.005).points


def _touch(points: np.ndarray, *targets) -> np.ndarray:
    """The surface samples nearest each target point: where fingers closing onto them would touch."""
    return np.array([points[np.argmin(np.linalg.norm(points - t, axis=1))] for t in targets])


def _box(half) -> object:
    return finish_object("object_0", "block", [Primitive("box", tuple(half))], mass=0.2)


def test_the_labels_are_the_samplers_families_and_none():
    assert GRASP_FAMILIES == (*FAMILIES, "none")


def test_a_box_enclosed_across_its_width_from_above_is_enclose():
    P = _surface(_box((0.05, 0.03, 0.025)), _pose(0.025))
    C = _touch(P, (0, -0.03, 0.035), (0, 0.03, 0.035))  # the two side faces, 1.5 cm below the top
    assert classify_grasp(_hand(DOWN, (0, 1, 0), (0, 0, 0.04)), C, P) == "enclose"


def test_a_plate_lying_flat_pinched_at_its_edge_is_a_rim_pinch():
    plate = make_object("plate", 0, size="medium")  # 22 cm across, 2.3 cm high
    P = _surface(plate, _pose(plate.extents[2] / 2))
    r = plate.extents[0] / 2
    C = _touch(P, (r - 0.012, 0, 0.02), (r, 0, 0.02))  # the fingers across the rim, closing radially
    assert np.ptp(C[:, 0]) < 0.03
    assert classify_grasp(_hand(DOWN, (1, 0, 0), (r - 0.006, 0, 0.03)), C, P) == "rim_pinch"


def test_a_standing_plate_pinched_across_its_thickness_at_its_top_is_a_rim_pinch():
    plate = make_object("plate", 0, size="medium")
    R = Rotation.from_euler("x", 90, degrees=True).as_matrix()  # its face normal along world y: it stands
    P = _surface(plate, _pose(plate.extents[0] / 2, R))
    top = P[:, 2].max()
    near_top = P[P[:, 2] > top - 0.01]
    C = near_top[[np.argmin(near_top[:, 1]), np.argmax(near_top[:, 1])]]  # across its rim's whole thickness
    assert classify_grasp(_hand(DOWN, (0, 1, 0), C.mean(axis=0)), C, P) == "rim_pinch"  # the hand centred on them


def test_a_standing_slab_pinched_across_its_whole_thickness_at_its_top_is_a_rim_pinch():
    """A thin wall held across all of its section: the wall rule (deep below the contacts and wide laterally)."""
    P = _surface(_box((0.1, 0.006, 0.1)), _pose(0.1))  # 20 x 1.2 x 20 cm, standing
    C = _touch(P, (0, -0.006, 0.19), (0, 0.006, 0.19))
    assert np.ptp(C[:, 1]) > 0.5 * np.ptp(P[:, 1])  # the whole section along the closing axis
    assert classify_grasp(_hand(DOWN, (0, 1, 0), (0, 0, 0.2)), C, P) == "rim_pinch"


def test_a_tall_narrow_box_held_across_its_whole_width_from_above_is_enclose():
    """Long along the approach but not laterally: a post, not a wall (the lateral condition of the wall rule)."""
    P = _surface(_box((0.0175, 0.0175, 0.15)), _pose(0.15))
    C = _touch(P, (0, -0.0175, 0.28), (0, 0.0175, 0.28))
    assert classify_grasp(_hand(DOWN, (0, 1, 0), (0, 0, 0.29)), C, P) == "enclose"


def test_three_fingers_squeezing_a_wide_bowls_rim_across_a_chord_is_enclose():
    """The thumb on one side of the rim, two fingers spread on the other, 8 cm apart along the closing axis of a
    20 cm bowl: less than half its extent, but no thin part is pinched (wider than the rim pinch's 4 cm)."""
    bowl = make_object("bowl", 0, size="medium")
    P = _surface(bowl, _pose(bowl.extents[2] / 2))
    R, top = bowl.extents[0] / 2, P[:, 2].max()
    rim = [(R * np.cos(t), R * np.sin(t), top) for t in np.radians([180.0, 100.0, -100.0])]
    C = _touch(P, *rim)
    assert np.ptp(C[:, 0]) > 0.04 and np.ptp(C[:, 0]) < 0.5 * np.ptp(P[:, 0])
    assert classify_grasp(_hand(DOWN, (1, 0, 0), (C[:, 0].mean(), 0, top)), C, P) == "enclose"


@pytest.mark.parametrize(("tilt", "family"), [(0.0, "enclose"), (SIDE_TILT_DEG - 5, "enclose"), (90.0, "side")])
def test_an_approach_far_from_straight_down_is_a_side_grasp(tilt, family):
    P = _surface(_box((0.05, 0.03, 0.025)), _pose(0.025))
    C = _touch(P, (0, -0.03, 0.025), (0, 0.03, 0.025))
    t = np.radians(tilt)
    approach = (np.sin(t), 0.0, -np.cos(t))  # tilted from straight down towards world +x
    assert classify_grasp(_hand(approach, (0, 1, 0), (0, 0, 0.025)), C, P) == family


def test_no_contact_or_no_opposing_contact_is_none():
    P = _surface(_box((0.05, 0.03, 0.025)), _pose(0.025))
    T = _hand(DOWN, (0, 1, 0), (0, 0, 0.04))
    assert classify_grasp(T, np.zeros((0, 3)), P) == "none"
    one_side = _touch(P, (0, 0.03, 0.035), (0.02, 0.03, 0.035))  # one finger on one face, nothing against it
    assert classify_grasp(T, one_side, P) == "none"
