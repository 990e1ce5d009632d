"""The sampler's fit of depth, centring and opening to the observed section (grasp_opt.methods.sampler)."""

import numpy as np
import pytest

from grasp_opt.hand_frame import hand_rotation
from grasp_opt.methods.sampler import ClosingPath, SamplerConfig, closing_tips_in_hand, fit_grasp_to_section
from grasp_opt.methods.section_profile import (
    OPENING_NARROW,
    OPENING_NOT_OPPOSED,
    OPENING_OK,
    opening_test,
    section_edges,
    section_profile,
)
from kinematics import load_robot
from robots import robot_names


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


def test_katana_fingers_close_along_the_closing_axis(katana):
    tips = closing_tips_in_hand(katana, np.array([katana.metadata.hand_dofs[0].open]))
    move = tips[-1] - tips[0]
    assert np.all(np.abs(move[:, 1]) > 0.03)  # each finger travels across the closing axis
    # pivoting fingers: the tips swing about 25 mm forward along the approach as they close, not sideways
    assert np.all(np.abs(move[:, 0] - 0.025) < 0.005) and np.all(np.abs(move[:, 2]) < 0.01)
    assert tips[0, :, 1].min() < -0.06 < 0.06 < tips[0, :, 1].max()  # open: about 13 cm between the tips


def test_fit_centres_the_hand_and_puts_the_contacts_low_on_the_section(katana):
    pool = box_points(0.06, 0.06, 0.08)
    p = np.array([0.0, 0.02, 0.08])  # a candidate off the middle, on the top face
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.0)  # top-down
    cfg = SamplerConfig(depth_window=0.0)
    tips = closing_tips_in_hand(katana, np.array([katana.metadata.hand_dofs[0].open]))
    centre, why = fit_grasp_to_section(pool, p, R, tips, 0.01, cfg, np.random.default_rng(0))
    assert why == "ok"
    assert abs(centre @ R[:, 1]) < 0.004  # moved along the closing axis to the section's middle
    # the jaws' contact depth (pads reach the sides) lies in the lower part of the box, above the table
    contact_z = centre[2] - tips[:, :, 0].mean()
    assert 0.08 * (1 - cfg.max_contact_fraction) - 0.006 <= contact_z <= 0.08 - 0.005


def test_fit_rejects_a_section_wider_than_the_opening(katana):
    pool = box_points(0.15, 0.06, 0.05)
    R = hand_rotation(np.array([0.0, 0.0, -1.0]), 0.0)
    tips = closing_tips_in_hand(katana, np.array([katana.metadata.hand_dofs[0].open]))
    centre, why = fit_grasp_to_section(
        pool, np.array([0.0, 0.0, 0.05]), R, tips, 0.01, SamplerConfig(), np.random.default_rng(0)
    )
    assert centre is None and why == "narrow"
    # turned by 90 degrees the same box is 6 cm across the closing axis: it fits
    R90 = hand_rotation(np.array([0.0, 0.0, -1.0]), np.pi / 2)
    _, why = fit_grasp_to_section(
        pool, np.array([0.0, 0.0, 0.05]), R90, tips, 0.01, SamplerConfig(), np.random.default_rng(0)
    )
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


@pytest.mark.parametrize("name", robot_names())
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


@pytest.mark.parametrize("name", robot_names())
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
        a = fit_grasp_to_section(
            pool,
            np.array([0.0, 0.0, 0.08]),
            R,
            ClosingPath(robot, hand, 9),
            0.03,
            SamplerConfig(),
            np.random.default_rng(1),
        )
        b = fit_grasp_to_section(
            pool, np.array([0.0, 0.0, 0.08]), R, full, 0.03, SamplerConfig(), np.random.default_rng(1)
        )
        assert a[1] == b[1]
        if a[0] is not None:
            np.testing.assert_array_equal(a[0], b[0])


def _unit(x):
    return x / np.linalg.norm(x)


def _section_reference(pool, p, R, band_half, cfg):
    """The section profile in plain NumPy (the sampler's code before it was compiled)."""
    d = pool - p
    u, v, w = d @ R[:, 0], d @ R[:, 1], d @ R[:, 2]
    band = np.abs(w) < band_half
    u, v = u[band], v[band]
    if len(u) < 3:
        return u, v, None
    top, far = u.min(), u.max()
    n_bins = int((far - top) / cfg.depth_bin) + 1
    k = np.minimum(((u - top) / cfg.depth_bin).astype(int), n_bins - 1)
    width = np.array([np.ptp(v[k == b]) if np.any(k == b) else 0.0 for b in range(n_bins)])
    widest = np.flatnonzero(width >= cfg.widest_fraction * width.max()).max()
    contact = min(top + (widest + 1.0) * cfg.depth_bin, top + cfg.max_contact_fraction * (far - top))
    return u, v, max(contact, top + 0.5 * cfg.depth_bin)


def test_compiled_section_equals_the_numpy_reference():
    cfg = SamplerConfig()
    rng = np.random.default_rng(2)
    pools = [box_points(0.05, 0.05, 0.08), rng.normal(0, 0.03, (400, 3)), rng.uniform(-0.1, 0.1, (3, 3))]
    for pool in pools:
        for _ in range(20):
            R = hand_rotation(_unit(rng.normal(size=3)), rng.uniform(0, 2 * np.pi))
            p = rng.normal(0, 0.02, 3)
            u, v, top, contact = section_profile(
                pool, p, R, 0.03, cfg.depth_bin, cfg.widest_fraction, cfg.max_contact_fraction
            )
            u_ref, v_ref, contact_ref = _section_reference(pool, p, R, 0.03, cfg)
            np.testing.assert_allclose(u, u_ref, rtol=0, atol=1e-15)
            np.testing.assert_allclose(v, v_ref, rtol=0, atol=1e-15)
            if contact_ref is None:
                assert np.isnan(contact) and np.isnan(top)
                continue
            assert contact == pytest.approx(contact_ref, abs=1e-15)
            reach = contact + 0.004
            mean, lo, hi = section_edges(u, v, reach)
            inside = v_ref[u_ref <= reach]
            assert (mean, lo, hi) == pytest.approx((inside.mean(), inside.min(), inside.max()), abs=1e-15)
    assert np.isnan(section_edges(np.array([1.0]), np.array([0.0]), 0.5)[0])  # nothing within reach


def test_opening_test_on_hand_made_fingertips():
    cos_tol = np.cos(np.radians(30.0))
    ends = np.zeros((2, 2, 3))
    ends[0, :, 1], ends[1, :, 1] = [-0.05, 0.05], [-0.01, 0.01]  # two jaws closing along y
    assert opening_test(ends, -0.03, 0.03, 0.01, cos_tol) == OPENING_OK
    assert opening_test(ends, -0.045, 0.045, 0.01, cos_tol) == OPENING_NARROW  # 9 cm + 2 cm margins > 10 cm
    sideways = ends.copy()
    sideways[1, 1, 1:] = [0.05, -0.04]  # the second jaw closes along z: not against the first
    assert opening_test(sideways, -0.03, 0.03, 0.01, cos_tol) == OPENING_NOT_OPPOSED
    still = ends.copy()
    still[1, 1] = still[0, 1] + [0, 0.0005, 0.0005]  # moves under 1 mm: does not count
    assert opening_test(still, -0.03, 0.03, 0.01, cos_tol) == OPENING_OK


def test_closing_path_memo_gives_the_same_ends(katana):
    memo: dict = {}
    for hand in np.random.default_rng(0).uniform(0.0, 0.015, 50):
        full = closing_tips_in_hand(katana, np.array([hand]), steps=5)
        np.testing.assert_array_equal(ClosingPath(katana, np.array([hand]), 5, memo).ends, full[[0, -1]])
    # every Katana pre-shape closes to the same jaw value; rounding of hand + (closed - hand) makes a few rows
    assert len(memo) <= 3
