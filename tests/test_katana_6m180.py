"""katana_gripper is the Neuronics Katana 6M180 with its angle gripper: the kinematics of the ROS description
(uos/katana_driver, katana_description/urdf/katana_300_6m180.urdf.xacro) and the KNI, the gripper's figures
(tip gap, retreat, speed), the grip force the drive stops at and its overrides (robots/katana_gripper/README.md)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from kinematics import hand_table
from sim.errors import SimError
from sim.finger_drive import DriveConfig, HandDrive
from sim.mjcf import MjcfBuilder

# katana_300_6m180.urdf.xacro: base_height, link2_length .. link5_length (m), "all values from the katana manual"
BASE_HEIGHT, L2, L3, L4, L5 = 0.2015, 0.19, 0.139, 0.1523, 0.1505
GRIPPER_LINK = 0.0323  # katana_gripper_joint: xyz="0 0 -0.0323" of the wrist roll link
FINGER_PIVOT = 0.034  # the finger macro: xyz="0.034 0 0" of the gripper link
# the URDF's joint limits (lower, upper), katana_motor1_pan_joint .. katana_motor5_wrist_roll_joint
URDF_LIMITS = [(-3.025528, 2.891097), (-0.135228, 2.168572), (-2.221804, 2.054223), (-2.033309, 1.876133),
               (-2.993240, 2.870985)]  # fmt: skip
URDF_FINGER = (-0.44, 0.30)  # closed, open (also katana_constants.h GRIPPER_CLOSED_ANGLE / GRIPPER_OPEN_ANGLE)
URDF_FINGER_VELOCITY = 0.718834  # rad/s
KNI_TOOL_PAST_J4 = 0.1473 + 0.1555  # m: KNI kinematics.h Link_length_180, "for anglegripper: 0.1555"


def _rpy(r, p, y) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _T(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), q: float = 0.0) -> np.ndarray:
    """A URDF joint: its origin, then a turn by q about its z axis."""
    T = np.eye(4)
    T[:3, :3] = _rpy(*rpy) @ _rpy(0.0, 0.0, q)
    T[:3, 3] = xyz
    return T


def _urdf_frames(q5, finger: float) -> dict[str, np.ndarray]:
    """The URDF's link frames (world = its base link) at arm angles ``q5`` and finger angle ``finger``."""
    pi = np.pi
    F = {"katana_link1": _T((0, 0, BASE_HEIGHT), q=q5[0])}
    F["katana_link2"] = F["katana_link1"] @ _T(rpy=(pi / 2, 0, 0), q=q5[1])
    F["katana_link3"] = F["katana_link2"] @ _T((L2, 0, 0), q=q5[2])
    F["katana_link4"] = F["katana_link3"] @ _T((L3, 0, 0), (pi, 0, 0), q=q5[3])
    F["katana_link5"] = F["katana_link4"] @ _T((L4, 0, 0), (pi / 2, 0, -pi / 2), q=q5[4])
    F["katana_gripper_base"] = F["katana_link5"] @ _T((0, 0, -GRIPPER_LINK), (0, pi / 2, 0))
    F["katana_r_finger"] = F["katana_gripper_base"] @ _T((FINGER_PIVOT, 0, 0), q=finger)
    F["katana_l_finger"] = F["katana_gripper_base"] @ _T((FINGER_PIVOT, 0, 0), (pi, 0, 0), q=finger)
    F["katana_gripper_tool_frame"] = F["katana_link5"] @ _T((0, 0, -L5), (0, pi / 2, 0))
    return F


def _theta(katana, arm=(0.0, 0.0, 0.0, 0.0, 0.0), gripper: float | None = None) -> np.ndarray:
    th = np.r_[arm, katana.metadata.hand_dofs[0].open if gripper is None else gripper]
    return th.astype(float)


def test_the_frames_are_the_urdf_chains(katana):
    """Every link frame is the URDF's at the same joint angles (finger angle negated), turned by a constant:
    the model's frames are parallel to the world at q = 0."""
    zero = _urdf_frames(np.zeros(5), 0.0)
    rng = np.random.default_rng(0)
    for theta in katana.random_theta(rng, 50):
        poses, urdf = katana.all_frame_poses(theta), _urdf_frames(theta[:5], -theta[5])
        for name, T_u in urdf.items():
            np.testing.assert_allclose(poses[name][:3, 3], T_u[:3, 3], atol=1e-12, err_msg=name)
            np.testing.assert_allclose(poses[name][:3, :3], T_u[:3, :3] @ zero[name][:3, :3].T, atol=1e-12)


def test_link_lengths_from_the_models_kinematics(katana):
    rng = np.random.default_rng(1)
    for theta in [np.zeros(6), *katana.random_theta(rng, 5)]:
        p = {k: T[:3, 3] for k, T in katana.all_frame_poses(theta).items()}
        assert p["katana_link2"][2] == pytest.approx(BASE_HEIGHT, abs=1e-12)  # joint 2 above the base plate
        assert np.linalg.norm(p["katana_link3"] - p["katana_link2"]) == pytest.approx(0.190, abs=1e-12)
        assert np.linalg.norm(p["katana_link4"] - p["katana_link3"]) == pytest.approx(0.139, abs=1e-12)
        assert np.linalg.norm(p["katana_link5"] - p["katana_link4"]) == pytest.approx(0.1523, abs=1e-12)
        assert np.linalg.norm(p["katana_gripper_tool_frame"] - p["katana_link5"]) == pytest.approx(0.1505, abs=1e-12)
        # the tool 0.3028 m past joint 4, where the KNI puts the angle gripper's (147.3 + 155.5 mm)
        tool = np.linalg.norm(p["katana_gripper_tool_frame"] - p["katana_link4"])
        assert tool == pytest.approx(KNI_TOOL_PAST_J4, abs=1e-9) and tool == pytest.approx(0.3028, abs=1e-12)
        # the finger pivots 0.034 m past the gripper body, the hand centre 0.065 m past the pivots, on the axis
        assert np.linalg.norm(p["katana_r_finger"] - p["katana_link5"]) == pytest.approx(0.0663, abs=1e-12)
        assert np.linalg.norm(p["katana_hand_center"] - p["katana_r_finger"]) == pytest.approx(0.065, abs=1e-12)


def test_reach_is_about_0_63_m(katana):
    stretched = katana.all_frame_poses(_theta(katana, gripper=0.44))
    assert stretched["katana_gripper_tool_frame"][:3, 3] == pytest.approx([0.6318, 0.0, BASE_HEIGHT], abs=1e-9)
    assert stretched["katana_fingertip_1"][0, 3] == pytest.approx(0.6436, abs=5e-4)  # the closed fingertips
    rng = np.random.default_rng(2)
    far = max(np.linalg.norm(katana.hand_pose(t)[:2, 3]) for t in katana.random_theta(rng, 2000))
    assert 0.58 < far <= 0.6318 - 0.0192 + 1e-9  # the hand centre, 1.9 cm short of the tool frame


def test_joint_limits_are_the_urdfs(katana):
    np.testing.assert_allclose(np.c_[katana.limits.lower[:5], katana.limits.upper[:5]], URDF_LIMITS, atol=1e-12)
    d = katana.metadata.hand_dofs[0]
    # finger angle = -(the URDF's): -0.30 fully open, 0.44 closed
    assert (d.open, d.closed, d.lower, d.upper) == (-URDF_FINGER[1], -URDF_FINGER[0], -0.30, 0.44)
    assert d.closing and d.joints == {"katana_r_finger": 1.0, "katana_l_finger": 1.0}
    model = mujoco.MjModel.from_xml_path(str(katana.model_path))
    for j in ("katana_r_finger", "katana_l_finger"):
        assert tuple(model.joint(j).range) == pytest.approx((-0.30, 0.44), abs=1e-12)
    home = katana.theta_home
    assert home == pytest.approx([0.0, 1.9, -1.3, 1.3, 0.0, -0.30])
    assert katana.limits.contains(home)


def test_the_hand_frame_convention(katana):
    """x approach (along the gripper's axis, away from the wrist), y closing (the fingers open to +-y), z lateral
    (the fingers' pivot axis); the origin on the axis between the pads."""
    rng = np.random.default_rng(3)
    for theta in katana.random_theta(rng, 5):
        P = katana.all_frame_poses(theta)
        T = katana.hand_pose(theta)
        axis = P["katana_r_finger"][:3, 3] - P["katana_link5"][:3, 3]
        assert T[:3, 0] == pytest.approx(axis / np.linalg.norm(axis), abs=1e-12)
        assert abs(P["katana_r_finger"][:3, :3][:, 2] @ T[:3, 2]) == pytest.approx(1.0, abs=1e-12)
        tips = (katana.fingertip_positions(theta) - T[:3, 3]) @ T[:3, :3]  # hand frame
        assert tips[0, 1] > 0 > tips[1, 1] and np.abs(tips[:, 2]).max() < 1e-12
        assert tips[0, 1] == pytest.approx(-tips[1, 1], abs=1e-12)  # symmetric about the hand centre


def _corners_in_hand(katana, value: float) -> np.ndarray:
    """The corners of the finger boxes, hand frame, at gripper value ``value``."""
    th = _theta(katana, gripper=value)
    T_inv = np.linalg.inv(katana.hand_pose(th))
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    out = []
    for i, T in enumerate(katana.geometry_poses(th)):
        if katana.finger_geometry[i]:
            P = T_inv @ T
            half = np.asarray(katana.geom_model.geometryObjects[i].geometry.halfSide)
            out.append((signs * half) @ P[:3, :3].T + P[:3, 3])
    return np.vstack(out)


def test_tip_gap_range_and_retreat(katana):
    def tips(value):
        return katana.fingertips_in_hand(np.array([[value]]))[0]

    closed, open_ = tips(0.44), tips(-0.30)
    assert np.ptp(closed[:, 1]) < 0.001  # the pads meet along the axis
    assert np.ptp(open_[:, 1]) == pytest.approx(0.130, abs=0.002)
    # the tips retreat about 25 mm along the approach as the fingers open
    assert closed[0, 0] - open_[0, 0] == pytest.approx(0.025, abs=0.001)
    # the open pads' nearest points (the corner where pad and knee meet): 96 mm (the mesh's 97 mm); closed: 0
    corners = _corners_in_hand(katana, -0.30)
    ahead = corners[corners[:, 0] > -0.03]  # the pads, not the shanks by the hub
    assert 2 * np.abs(ahead[:, 1]).min() == pytest.approx(0.096, abs=0.002)
    shut = _corners_in_hand(katana, 0.44)
    assert 2 * np.abs(shut[shut[:, 0] > -0.03][:, 1]).min() < 0.001
    # the hand's maximal opening (the pads' last 2 cm) is what hand.json's enclosed volume states
    table = hand_table(katana)
    assert table.max_opening == pytest.approx(0.105, abs=0.002)
    assert table.max_opening == pytest.approx(np.ptp(katana.metadata.enclosed_volume.closing), abs=0.002)
    assert table.palm_face == pytest.approx(katana.metadata.enclosed_volume.approach[0], abs=1e-6)
    assert open_[0, 0] == pytest.approx(katana.metadata.enclosed_volume.approach[1], abs=1e-4)


def test_the_fingers_follow_the_mesh(katana):
    """The finger mesh (katana_gripper_r_finger.stl, finger frame at angle 0): tip (86.7, 41.0) mm, pad
    corner (62.9, 31.4) mm; fingers 20 mm wide; every finger point within hand_radius of the hand centre."""
    theta = _theta(katana, gripper=0.0)
    P = katana.all_frame_poses(theta)
    tip = np.linalg.inv(P["katana_r_finger"]) @ np.r_[P["katana_fingertip_1"][:3, 3], 1.0]
    assert tip[:3] == pytest.approx([0.0867, 0.0410, 0.0], abs=5e-4)
    widths = [
        2 * g.geometry.halfSide[2] for i, g in enumerate(katana.geom_model.geometryObjects) if katana.finger_geometry[i]
    ]
    assert widths == pytest.approx([0.020] * 6)
    for value in np.linspace(-0.30, 0.44, 9):
        assert np.linalg.norm(_corners_in_hand(katana, value), axis=1).max() < katana.metadata.hand_radius


# ---------------------------------------------------------------------------- the drive
def _hand_over_box(katana, half_width: float | None):
    """The floating hand pointing down (hand centre at z 0.3), over a fixed box 2 half_width wide along the
    closing axis whose top is 2 cm above the hand centre (no box when None); the fingers open, at rest."""
    theta = katana.theta_home
    T_hand = np.eye(4)
    T_hand[:3, :3] = np.c_[[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    T_hand[:3, 3] = [0.0, 0.0, 0.3]
    root = T_hand @ np.linalg.inv(katana.hand_pose(theta)) @ katana.frame_pose(theta, katana.metadata.hand_root_body)
    b = MjcfBuilder("katana_drive")
    b.add_floating_hand(katana, root)
    if half_width is not None:
        b.add_xml(f'<geom name="box" type="box" size="0.05 {half_width} 0.05" pos="0 0 0.27" condim="4"/>')
    model = mujoco.MjModel.from_xml_string(b.to_xml())
    data = mujoco.MjData(model)
    d = katana.metadata.hand_dofs[0]
    for j, q in d.joint_positions(d.open).items():
        data.qpos[model.joint(j).qposadr[0]] = q
    data.ctrl[model.actuator(d.actuator).id] = d.open
    for _ in range(100):
        mujoco.mj_step(model, data)
    return model, data


def test_the_drive_closes_at_0_72_rad_per_s(katana):
    drive = katana.metadata.drive
    assert drive.closing_speed == pytest.approx(URDF_FINGER_VELOCITY, abs=0.002)
    model, data = _hand_over_box(katana, None)
    rep = HandDrive(model, katana).close(data)
    (f,) = rep.fingers
    assert f.primary_stop == "limit"
    # 0.74 rad at 0.72 rad/s after the 0.1 s spin-up
    assert f.stop_time == pytest.approx(0.74 / 0.72 + 0.05, abs=0.03)
    assert rep.peak_speed < 1.05 * drive.closing_speed


def test_the_grip_force_is_20_n_per_finger_and_can_be_set_per_drive(katana):
    drive = katana.metadata.drive
    assert drive.grip_lever == pytest.approx(2 * 0.065)  # two fingers at a 65 mm lever
    assert drive.primary_stall == pytest.approx(20.0 * drive.grip_lever)
    for force in (None, 8.0, 20.0):
        model, data = _hand_over_box(katana, 0.02)
        hd = HandDrive(model, katana)
        if force is not None:
            hd.set_stall_force(force)
        stall = drive.primary_stall if force is None else force * drive.grip_lever
        assert hd.primary_stall == pytest.approx(stall)
        (f,) = hd.close(data).fingers
        assert f.primary_stop == "contact"
        assert f.primary_force == pytest.approx(stall, rel=0.15), force
        # each finger presses on the box with its half of the torque over its lever (within 25 %)
        box = model.geom("box").id
        push = 0.0
        for i in range(data.ncon):
            c = data.contact[i]
            other = model.geom(c.geom2 if c.geom1 == box else c.geom1).name
            if box in (c.geom1, c.geom2) and other.startswith("katana_r_finger"):
                fc = np.zeros(6)
                mujoco.mj_contactForce(model, data, i, fc)
                push += fc[0]
        assert push == pytest.approx(stall / 2 / 0.065, rel=0.25), (force, push)


def test_the_stall_can_be_set_per_closing_and_is_checked(katana, wam):
    model, data = _hand_over_box(katana, 0.02)
    hd = HandDrive(model, katana)
    (f,) = hd.close(data, config=DriveConfig(primary_stall=1.04)).fingers  # 8 N per finger
    assert f.primary_stop == "contact" and f.primary_force == pytest.approx(1.04, rel=0.15)
    assert hd.primary_stall == katana.metadata.drive.primary_stall  # the override was for that closing only
    with pytest.raises(SimError, match="force limit"):
        hd.set_stall_force(30.0)  # 3.9 N m: beyond the servo's 3 N m, it could never stop on it
    with pytest.raises(SimError, match="force limit"):
        hd.close(data, config=DriveConfig(primary_stall=3.0))
    for bad in (0.0, -1.0, float("nan"), "abc"):
        with pytest.raises(SimError):
            hd.set_primary_stall(bad)
    wam_model = mujoco.MjModel.from_xml_path(str(wam.model_path))
    with pytest.raises(SimError, match="grip_lever"):
        HandDrive(wam_model, wam).set_stall_force(10.0)
