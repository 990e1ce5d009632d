"""The sampler's fit of depth, centring and opening to the observed section (grasp_opt.sampler)."""

import numpy as np
import pytest

from grasp_opt.hand_frame import hand_rotation
from grasp_opt.sampler import ClosingPath, SamplerConfig, _bin_widths, closing_tips_in_hand, fit_grasp_to_section
from kinematics import load_robot


def box_points(width_y: float, width_x: float, height: float, spacing: float = 0.004) -> np.ndarray:
    """Visible surface points (world) of a box on z = 0 centred at the origin: top and the four sides."""
    xs = np.arange(-width_x / 2, width_x / 2 + 1e-9, spacing)
    ys = np.arange(-width_y / 2, width_y / 2 + 1e-9, spacing)
    zs = np.arange(0.012, height + 1e-9, spacing)
    top = np.array([(x, y, height) for x in xs for y in ys])
    sides = [(x, y, z) for z in zs for x in xs for y in (ys[0], ys[-1])]
    sides += [(x, y, z) for z in zs for y in ys for x in (xs[0], xs[-1])]
    return np.vstack([top, np.array(sides)])


@pytest.fixture(scope="module")
def katana():
    return load_robot("katana_gripper")


@pytest.fixture(scope="module")
def barrett():
    return load_robot("wam_barrett")


def test_katana_jaws_close_along_the_closing_axis(katana):
    tips = closing_tips_in_hand(katana, np.array([0.0]))
    move = tips[-1] - tips[0]
    assert np.all(np.abs(move[:, 1]) > 0.03)  # each jaw travels across the closing axis
    assert np.all(np.abs(move[:, 0]) < 0.01) and np.all(np.abs(move[:, 2]) < 0.01)
    assert tips[0, :, 1].min() < -0.05 < 0.05 < tips[0, :, 1].max()  # open: about 11 cm between the pads


def test_fit_centres_the_hand_and_puts_the_contacts_low_on_the_section(katana):
    pool = box_points(0.06, 0.06, 0.08)
    p = np.array([0.0, 0.02, 0.08])  # a candidate off the middle, on the top face
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.0)  # top-down
    cfg = SamplerConfig(depth_window=0.0)
    tips = closing_tips_in_hand(katana, np.array([0.0]))
    centre, why = fit_grasp_to_section(pool, p, R, tips, 0.01, cfg, np.random.default_rng(0))
    assert why == "ok"
    assert abs(centre @ R[:, 1]) < 0.004  # moved along the closing axis to the section's middle
    # the jaws' contact depth (pads reach the sides) lies in the lower part of the box, above the table
    contact_z = centre[2] - tips[:, :, 0].mean()
    assert 0.08 * (1 - cfg.max_contact_fraction) - 0.006 <= contact_z <= 0.08 - 0.005


def test_fit_rejects_a_section_wider_than_the_opening(katana):
    pool = box_points(0.15, 0.06, 0.05)
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.0)
    tips = closing_tips_in_hand(katana, np.array([0.0]))
    centre, why = fit_grasp_to_section(pool, np.array([0.0, 0.0, 0.05]), R, tips, 0.01, SamplerConfig(),
                                       np.random.default_rng(0))  # fmt: skip
    assert centre is None and why == "narrow"
    # turned by 90 degrees the same box is 6 cm across the closing axis: it fits
    R90 = hand_rotation(np.array([0.0, 0.0, -1.0]), np.pi / 2)
    _, why = fit_grasp_to_section(pool, np.array([0.0, 0.0, 0.05]), R90, tips, 0.01, SamplerConfig(),
                                  np.random.default_rng(0))  # fmt: skip
    assert why == "ok"


def test_barrett_spread_fingers_are_not_opposed(barrett):
    pool = box_points(0.06, 0.06, 0.08)
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.0)
    p = np.array([0.0, 0.0, 0.08])
    rng = np.random.default_rng(0)
    straight = closing_tips_in_hand(barrett, np.array([0.0, 0.0, 0.0, 0.0]))
    assert fit_grasp_to_section(pool, p, R, straight, 0.045, SamplerConfig(), rng)[1] == "ok"
    spread = closing_tips_in_hand(barrett, np.array([np.pi / 2, 0.0, 0.0, 0.0]))
    assert fit_grasp_to_section(pool, p, R, spread, 0.045, SamplerConfig(), rng)[1] in ("not_opposed", "narrow")


@pytest.mark.parametrize("name", ["katana_gripper", "wam_barrett"])
def test_closing_tips_equal_the_robots_own_forward_kinematics(name):
    """The fast path (``Robot.fingertips_in_hand``: one input check, only the frames used) gives exactly what
    ``Robot.fingertip_positions`` and ``Robot.hand_pose`` give, row by row, for random pre-shapes."""
    robot = load_robot(name)
    meta = robot.metadata
    lo = np.array([d.lower for d in meta.hand_dofs])
    hi = np.array([d.upper for d in meta.hand_dofs])
    closed = np.array([d.closed if d.closing else 0.0 for d in meta.hand_dofs])
    rng = np.random.default_rng(3)
    for _ in range(5):
        hand = rng.uniform(lo, hi)
        tips = closing_tips_in_hand(robot, hand, steps=7)
        target = np.where([d.closing for d in meta.hand_dofs], closed, hand)
        for k, t in enumerate(np.linspace(0.0, 1.0, 7)):
            theta = np.concatenate([np.zeros(robot.n_arm), hand + t * (target - hand)])
            T = np.linalg.inv(robot.transform_base_to_world) @ robot.hand_pose(theta)
            world = robot.fingertip_positions(theta)
            base = (world - robot.transform_base_to_world[:3, 3]) @ robot.transform_base_to_world[:3, :3]
            np.testing.assert_allclose(tips[k], (base - T[:3, 3]) @ T[:3, :3], atol=1e-12)
    with pytest.raises(Exception, match="hand_rows"):
        robot.fingertips_in_hand(np.full((2, len(meta.hand_dofs)), np.nan))


def test_hand_rotation_is_a_right_handed_frame_on_the_approach():
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        roll = rng.uniform(0, 2 * np.pi)
        R = hand_rotation(a, roll)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_array_equal(R[:, 0], a)
        np.testing.assert_allclose(R[:, 2], np.cross(a, R[:, 1]), atol=0)  # the same arithmetic as np.cross


@pytest.mark.parametrize("name", ["wam_barrett", "katana_gripper"])
def test_lazy_closing_path_gives_the_full_paths_values(name):
    """``ClosingPath`` computes its two ends first and the middle rows on demand: the same values, bit for
    bit, as the whole path in one call, and a section fit with it gives the same centre and reason."""
    robot = load_robot(name)
    meta = robot.metadata
    lo = np.array([d.lower for d in meta.hand_dofs])
    hi = np.array([d.upper for d in meta.hand_dofs])
    rng = np.random.default_rng(5)
    pool = box_points(0.05, 0.05, 0.08)
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.3)
    for _ in range(5):
        hand = rng.uniform(lo, hi)
        path = ClosingPath(robot, hand, steps=9)
        full = closing_tips_in_hand(robot, hand, steps=9)
        np.testing.assert_array_equal(path.ends, full[[0, -1]])
        np.testing.assert_array_equal(path.rows, full)
        a = fit_grasp_to_section(pool, np.array([0.0, 0.0, 0.08]), R, ClosingPath(robot, hand, 9), 0.03,
                                 SamplerConfig(), np.random.default_rng(1))  # fmt: skip
        b = fit_grasp_to_section(pool, np.array([0.0, 0.0, 0.08]), R, full, 0.03, SamplerConfig(),
                                 np.random.default_rng(1))  # fmt: skip
        assert a[1] == b[1]
        if a[0] is not None:
            np.testing.assert_array_equal(a[0], b[0])


def test_bin_widths_equal_the_per_bin_extent():
    rng = np.random.default_rng(2)
    for n_bins in (1, 4, 9):
        k = rng.integers(0, n_bins, size=40)
        k[k == n_bins - 1] = 0  # an empty last bin (when n_bins > 1)
        v = rng.normal(size=40)
        expected = [np.ptp(v[k == b]) if np.any(k == b) else 0.0 for b in range(n_bins)]
        np.testing.assert_array_equal(_bin_widths(k, v, n_bins), expected)
