"""sim.finger_drive: the hands close like the real drives (speed, breakaway, holding, balanced fingers)."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from sim.errors import SimError
from sim.finger_drive import HandDrive
from sim.mjcf import FLOATING_MOCAP, MjcfBuilder
from sim.scene import make_scene
from sim.scripted import top_down_grasp

HAND_CENTRE_W = np.array([0.0, 0.0, 0.3])  # [m] where the hand centre hangs in the small models


def _top_down(robot) -> np.ndarray:
    """transform_root_to_world putting the hand centre at HAND_CENTRE_W, approach -z, closing +y (world)."""
    theta = robot.theta_home
    T_hand = np.eye(4)
    T_hand[:3, :3] = np.c_[[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    T_hand[:3, 3] = HAND_CENTRE_W
    return T_hand @ np.linalg.inv(robot.hand_pose(theta)) @ robot.frame_pose(theta, robot.metadata.hand_root_body)


def _set_hand(model, data, robot, hand_values) -> None:
    """Hand joints at ``hand_values`` (couplings and offsets applied), servo targets there, at rest."""
    for dof, v in zip(robot.metadata.hand_dofs, hand_values, strict=True):
        for j, q in dof.joint_positions(v).items():
            data.qpos[model.joint(j).qposadr[0]] = q
        data.ctrl[model.actuator(dof.actuator).id] = v
    mujoco.mj_forward(model, data)
    for _ in range(100):
        mujoco.mj_step(model, data)


def _hand_model(robot, box_half_width: float | None, box_top: float = 0.02):
    """A floating hand (welded to a fixed mocap body) over a fixed box ``2 * box_half_width`` wide along the
    closing axis, 10 cm tall, its top ``box_top`` above the hand centre (no box when None)."""
    b = MjcfBuilder("drive_test")
    b.add_floating_hand(robot, _top_down(robot))
    if box_half_width is not None:
        b.add_xml(
            f'<geom name="fixed_box" type="box" size="0.05 {box_half_width} 0.05" pos="{HAND_CENTRE_W[0]} '
            f'{HAND_CENTRE_W[1]} {HAND_CENTRE_W[2] + box_top - 0.05}" condim="4" friction="0.6 0.02 0.0001"/>'
        )
    model = mujoco.MjModel.from_xml_string(b.to_xml())
    data = mujoco.MjData(model)
    _set_hand(model, data, robot, [d.open for d in robot.metadata.hand_dofs])
    return model, data


def _q(model, data, joint: str) -> float:
    return float(data.qpos[model.joint(joint).qposadr[0]])


def test_the_barretthand_closes_on_air_in_about_a_second_at_its_speed(wam):
    model, data = _hand_model(wam, None)
    rep = HandDrive(model, wam).close(data)
    assert [f.primary_stop for f in rep.fingers] == ["limit"] * 3
    # BH8-280: fully open to fully closed in 1.0 s (2.44 rad); the drive spins up in 0.1 s
    assert all(0.95 < f.stop_time < 1.15 for f in rep.fingers), [f.stop_time for f in rep.fingers]
    assert rep.peak_speed < 1.05 * wam.metadata.drive.closing_speed  # no slamming (was 22.8 rad/s)


def test_torqueswitch_proximal_stops_on_contact_and_the_distal_curls_on(wam):
    """A wide box 2.5 cm under the palm: the proximal links land on its top and stop (breakaway); the distal
    links curl on alone until they press on the box (stall)."""
    model, data = _hand_model(wam, 0.10, box_top=0.165 - 0.0795 - 0.025)
    rep = HandDrive(model, wam).close(data)
    for k, f in zip((1, 2, 3), rep.fingers, strict=True):
        assert f.primary_stop == "contact" and f.coupled_stop == "stall", f
        assert 0.2 < f.primary_position < 1.0  # stopped on the box top, far from the closed limit 2.44
        coupled = wam.metadata.hand_dofs[k].joint_positions(f.primary_position)[f"bh_f{k}_dist"]
        assert _q(model, data, f"bh_f{k}_dist") > coupled + 0.2  # the distal went on beyond the coupling
        assert f.coupled_force == pytest.approx(wam.metadata.drive.coupled_stall, rel=0.2)
    assert rep.peak_speed < 1.05 * wam.metadata.drive.closing_speed


def test_a_distal_link_that_lands_first_stalls_at_once(wam):
    """The box's side under the fingertips: the distal links touch first, the load reaches the proximal drive
    through the coupling (breakaway), and the distal is already loaded (stall, no further curl)."""
    model, data = _hand_model(wam, 0.03)
    rep = HandDrive(model, wam).close(data)
    for f in rep.fingers:
        assert f.primary_stop == "contact" and f.coupled_stop == "stall", f
        assert 0.8 < f.primary_position < 2.0


def test_a_stalled_finger_holds_against_the_object(wam):
    """Not backdrivable: 5 N m opening finger 3 (about 50 N at its tip, over twice the hand's 20 N passive
    fingertip force) moves it by the servo's compliance only (< 0.03 rad), and the distal holds as well."""
    model, data = _hand_model(wam, 0.03)
    HandDrive(model, wam).close(data)
    prox, dist = model.joint("bh_f3_prox"), model.joint("bh_f3_dist")
    q0, d0 = _q(model, data, "bh_f3_prox"), _q(model, data, "bh_f3_dist")
    data.qfrc_applied[prox.dofadr[0]] = -5.0
    data.qfrc_applied[dist.dofadr[0]] = -1.0
    for _ in range(250):
        mujoco.mj_step(model, data)
    assert abs(_q(model, data, "bh_f3_prox") - q0) < 0.03
    assert abs(_q(model, data, "bh_f3_dist") - d0) < 0.06


def _finger_corners_in_hand(robot, value: float) -> np.ndarray:
    """The corners of the finger boxes (hand frame) at gripper value ``value``."""
    th = robot.theta_home.copy()
    th[robot.n_arm :] = value
    T_inv = np.linalg.inv(robot.hand_pose(th))
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    out = []
    for i, T in enumerate(robot.geometry_poses(th)):
        if robot.finger_geometry[i]:
            P = T_inv @ T
            out.append((signs * np.asarray(robot.geom_model.geometryObjects[i].geometry.halfSide)) @ P[:3, :3].T)
            out[-1] += P[:3, 3]
    return np.vstack(out)


def _first_touch(robot, half_width: float, box_top: float) -> float:
    """The gripper value where a finger corner below ``box_top`` (hand-frame approach > -box_top) first reaches
    the side of a box ``2 * half_width`` wide (bisection between open and closed)."""
    d = robot.metadata.hand_dofs[0]
    lo, hi = d.open, d.closed
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        c = _finger_corners_in_hand(robot, mid)
        lo, hi = (mid, hi) if np.abs(c[c[:, 0] > -box_top, 1]).min() > half_width else (lo, mid)
    return lo


def test_the_gripper_uses_the_same_interface_and_stops_at_its_grip_force(katana):
    model, data = _hand_model(katana, 0.02)
    rep = HandDrive(model, katana).close(data)
    (f,) = rep.fingers
    assert f.primary_stop == "contact" and f.coupled_stop is None
    # the pads' nearest points (where a finger's pad meets its knee) on the box: 0.157 rad; 0.03 rad is 2 mm there
    assert f.primary_position == pytest.approx(_first_touch(katana, 0.02, 0.02), abs=0.03)
    assert f.primary_force == pytest.approx(katana.metadata.drive.primary_stall, rel=0.15)
    assert rep.peak_speed < 1.05 * katana.metadata.drive.closing_speed


def test_a_torque_hold_presses_on_where_the_object_gives_way_and_a_position_hold_does_not(katana):
    """The Katana closed on a fixed 4 cm box; then the box stops colliding (an object slipping out of the grip).
    Held in position, the finger moves on by the servo's stretch at the stall only; held with torque
    (``HandDrive.hold`` before every step), it closes on towards its limit. While the box is there, the torque
    hold presses with the stall."""
    joint = next(iter(katana.metadata.hand_dofs[0].joints))
    stall = katana.metadata.drive.primary_stall
    moved = {}
    for mode in ("position", "torque"):
        model, data = _hand_model(katana, 0.02)
        drive = HandDrive(model, katana)
        drive.close(data)
        act = model.actuator(katana.metadata.hand_dofs[0].actuator).id
        forces = []
        for _ in range(150):  # 0.3 s in contact
            if mode == "torque":
                drive.hold(data)
            mujoco.mj_step(model, data)
            forces.append(float(data.actuator_force[act]))
        if mode == "torque":
            assert np.allclose(forces[10:], stall, rtol=0.15)
        q0 = _q(model, data, joint)
        box = model.geom("fixed_box").id
        model.geom_contype[box] = model.geom_conaffinity[box] = 0
        for _ in range(250):  # 0.5 s without the box
            if mode == "torque":
                drive.hold(data)
            mujoco.mj_step(model, data)
        moved[mode] = _q(model, data, joint) - q0
    kp = 50.0  # the gripper servo's gain (robots/katana_gripper/README.md)
    assert moved["position"] < stall / kp + 0.02
    assert moved["torque"] > 0.15


def test_hold_before_any_closing_is_refused(katana):
    model, data = _hand_model(katana, 0.02)
    with pytest.raises(SimError, match="close the hand first"):
        HandDrive(model, katana).hold(data)


def test_a_hand_without_a_drive_section_is_refused(katana):
    robot = katana.placed(katana.transform_base_to_world)
    robot.metadata = dataclasses.replace(robot.metadata, drive=None)
    model, _ = _hand_model(katana, None)
    with pytest.raises(SimError, match="drive"):
        HandDrive(model, robot)


@pytest.mark.parametrize("name,above", [("wam_barrett", 0.015), ("katana_gripper", 0.01)])
def test_a_floating_hand_grasps_a_free_block_without_shoving_it(name, above):
    """A scene from make_scene: top-down over a block, fingers wide open, close, lift 10 cm."""
    scene = make_scene("single", name, seed=3, object_class="block")
    robot = scene.robot
    theta = top_down_grasp(scene, above)
    model, data = scene.model("floating"), scene.initial_data("floating")
    T_root = robot.frame_pose(theta, robot.metadata.hand_root_body)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, T_root[:3, :3].reshape(9))
    mocap = model.body(FLOATING_MOCAP).mocapid[0]
    data.mocap_pos[mocap], data.mocap_quat[mocap] = T_root[:3, 3], quat
    free = model.joint(f"{FLOATING_MOCAP}/free").qposadr[0]
    data.qpos[free : free + 7] = np.r_[T_root[:3, 3], quat]
    _set_hand(model, data, robot, [d.open for d in robot.metadata.hand_dofs])
    block = model.body(scene.objects[scene.target].body).id
    p0 = data.xpos[block].copy()
    rep = HandDrive(model, robot).close(data)
    moved = float(np.linalg.norm(data.xpos[block] - p0))
    assert moved < 0.02, rep  # the fingers do not shove the block away (was 1-2 cm of drag, and worse)
    assert all(f.primary_stop == "contact" for f in rep.fingers)
    assert all(f.pushed_back < 0.02 for f in rep.fingers)  # finger 3 is not pushed back by fingers 1 and 2
    z0 = data.xpos[block][2]
    for k in range(500):
        s = (k + 1) / 500
        data.mocap_pos[mocap] = T_root[:3, 3] + [0.0, 0.0, 0.10 * s * s * (3 - 2 * s)]
        mujoco.mj_step(model, data)
    for _ in range(250):
        mujoco.mj_step(model, data)
    assert data.xpos[block][2] - z0 > 0.08


def test_a_trial_config_names_an_unknown_hold():
    from sim.trial import TrialConfig

    assert TrialConfig(hold="torque").validate().hold == "torque"
    with pytest.raises(SimError, match="TrialConfig.hold must be None or one of position, torque"):
        TrialConfig(hold="stiff").validate()
