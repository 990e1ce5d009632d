"""The robot folders: registry, files, MuJoCo compile + 1 s of holding, Pinocchio/MuJoCo agreement."""

from __future__ import annotations

import json
import shutil

import mujoco
import numpy as np
import pytest

import robots
from kinematics import InputError, RobotModelError, RobotNotFoundError, load_robot


def test_registry_is_sorted_and_every_folder_has_its_files():
    assert list(robots.REGISTRY) == sorted(robots.REGISTRY)
    for name in robots.robot_names():
        folder = robots.robot_folder(name)
        for f in robots.REQUIRED_FILES:
            assert (folder / f.format(name=name)).is_file(), f"{name} lacks {f}"


def test_theta_dimensions(katana, wam):
    assert katana.dof == 6 and wam.dof == 11
    assert len(katana.metadata.arm_joints) == 5 and len(wam.metadata.arm_joints) == 7


def _mujoco(robot):
    model = mujoco.MjModel.from_xml_path(str(robot.model_path))
    return model, mujoco.MjData(model)


def test_simulates_one_second_from_home_holding_itself(robot):
    model, data = _mujoco(robot)
    mujoco.mj_resetDataKeyframe(model, data, model.key(robot.metadata.home_keyframe).id)
    q0 = data.qpos.copy()
    for _ in range(int(1.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    assert np.all(np.isfinite(data.qpos))
    arm = [model.joint(j).qposadr[0] for j in robot.metadata.arm_joints]
    assert np.max(np.abs(data.qpos[arm] - q0[arm])) < 0.01  # radians: the controllers hold the arm


def test_pinocchio_and_mujoco_forward_kinematics_agree(robot):
    model, data = _mujoco(robot)
    rng = np.random.default_rng(0)
    names = [model.body(i).name for i in range(1, model.nbody)]
    for theta in robot.random_theta(rng, 100):
        q = robot.expand(theta)
        for j, v in zip(robot.joint_names, q, strict=True):
            data.qpos[model.joint(j).qposadr[0]] = v
        mujoco.mj_kinematics(model, data)
        poses = robot.all_frame_poses(theta)
        for n in names:
            T = poses[n]
            np.testing.assert_allclose(T[:3, 3], data.body(n).xpos, atol=1e-9, err_msg=n)
            np.testing.assert_allclose(T[:3, :3], data.body(n).xmat.reshape(3, 3), atol=1e-9, err_msg=n)


def test_joint_limits_are_equal_in_both_parsers(robot):
    model, _ = _mujoco(robot)
    for j in robot.joint_names:
        lo, hi = model.joint(j).range
        iq = robot.model.joints[robot.model.getJointId(j)].idx_q
        assert robot.model.lowerPositionLimit[iq] == pytest.approx(lo, abs=1e-12)
        assert robot.model.upperPositionLimit[iq] == pytest.approx(hi, abs=1e-12)


def test_mujoco_equalities_match_the_metadata_couplings(robot):
    """The hand metadata's couplings (scale and offset) are the MJCF's joint equalities (one source of truth):
    q1 = polycoef[0] + polycoef[1] q2, with q = scale * value + offset for both joints."""
    model, _ = _mujoco(robot)
    assert model.neq > 0
    for k in range(model.neq):
        j1, j2 = model.joint(model.eq_obj1id[k]).name, model.joint(model.eq_obj2id[k]).name
        c0, c1 = model.eq_data[k][0], model.eq_data[k][1]
        dof = next(d for d in robot.metadata.hand_dofs if j1 in d.joints and j2 in d.joints)
        assert dof.joints[j1] == pytest.approx(c1 * dof.joints[j2])
        assert dof.offset(j1) == pytest.approx(c0 + c1 * dof.offset(j2))


def test_theta_expansion_respects_the_couplings(wam, katana):
    theta = wam.theta_home.copy()
    theta[7:] = [0.7, 1.0, 1.5, 2.0]
    q = dict(zip(wam.joint_names, wam.expand(theta), strict=True))
    assert q["bh_f1_spread"] == q["bh_f2_spread"] == 0.7
    # BH8-280: distal = 0.344 x proximal (URDF mimic 0.84/2.44) + the fixed 42 degrees of the distal link
    for i, v in zip((1, 2, 3), (1.0, 1.5, 2.0), strict=True):
        assert q[f"bh_f{i}_prox"] == v
        assert q[f"bh_f{i}_dist"] == pytest.approx(0.84 / 2.44 * v + np.radians(42.0), abs=1e-12)
    np.testing.assert_allclose(wam.contract(wam.expand(theta)), theta, atol=1e-12)
    for d in wam.metadata.hand_dofs:  # the helper the simulator uses gives the same joint positions
        for j, v in d.joint_positions(theta[7 + wam.metadata.hand_dofs.index(d)]).items():
            assert q[j] == pytest.approx(v, abs=1e-12)
    qk = dict(zip(katana.joint_names, katana.expand(np.r_[np.zeros(5), 0.2]), strict=True))
    assert qk["katana_r_finger"] == qk["katana_l_finger"] == 0.2
    batch = wam.expand(np.stack([theta, wam.theta_home]))
    np.testing.assert_allclose(batch[0], wam.expand(theta))


def test_unknown_robot_lists_the_known_ones():
    with pytest.raises(RobotNotFoundError) as e:
        load_robot("ur5_robotiq")
    assert "katana_gripper" in str(e.value) and "wam_barrett" in str(e.value)


def test_a_user_folder_loads_and_a_malformed_one_names_file_and_field(tmp_path):
    src = robots.robot_folder("katana_gripper")
    good = tmp_path / "my_robot"
    shutil.copytree(src, good)
    assert load_robot(good).dof == 6
    meta = json.loads((good / "hand.json").read_text())
    del meta["hand_radius"]
    (good / "hand.json").write_text(json.dumps(meta))
    with pytest.raises(RobotModelError, match=r"hand\.json.*hand_radius"):
        load_robot(good)
    meta["hand_radius"] = 0.06
    meta["arm_joints"][0] = "no_such_joint"
    (good / "hand.json").write_text(json.dumps(meta))
    with pytest.raises(RobotModelError, match=r"hand\.json.*arm_joints.*no_such_joint"):
        load_robot(good)
    (good / "hand.json").write_text("{not json")
    with pytest.raises(RobotModelError, match=r"hand\.json.*not valid JSON"):
        load_robot(good)
    meta["arm_joints"][0] = "katana_j1"
    meta["hand_dofs"][0]["joints"]["katana_l_finger"] = [1.0, 0.0]  # a list is not the coupling format
    (good / "hand.json").write_text(json.dumps(meta))
    with pytest.raises(RobotModelError, match=r"hand\.json.*hand_dofs\[0\]\.joints\.katana_l_finger.*scale"):
        load_robot(good)
    meta["hand_dofs"][0]["joints"]["katana_l_finger"] = {"scale": 1.0, "offset": 0.05}  # leaves the joint range
    (good / "hand.json").write_text(json.dumps(meta))
    with pytest.raises(RobotModelError, match=r"hand\.json.*katana_l_finger"):
        load_robot(good)


@pytest.mark.parametrize("bad", [np.zeros(5), np.full(6, np.nan), np.r_[np.zeros(5), np.inf], "abc"])
def test_bad_theta_raises_value_error_naming_it(katana, bad):
    with pytest.raises(InputError, match="theta"):
        katana.hand_pose(bad)
    assert issubclass(InputError, ValueError)


def test_frame_jacobian_matches_finite_differences(robot):
    rng = np.random.default_rng(3)
    frame = robot.metadata.hand_frame
    for theta in robot.random_theta(rng, 5):
        J = robot.frame_jacobian(theta, frame)
        h = 1e-6
        T0 = robot.frame_pose(theta, frame)
        for k in range(robot.dof):
            d = np.zeros(robot.dof)
            d[k] = h
            Tp, Tm = robot.frame_pose(theta + d, frame), robot.frame_pose(theta - d, frame)
            np.testing.assert_allclose((Tp[:3, 3] - Tm[:3, 3]) / (2 * h), J[:3, k], atol=1e-6)
            dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T0[:3, :3].T
            np.testing.assert_allclose([dR[2, 1], dR[0, 2], dR[1, 0]], J[3:, k], atol=1e-6)


def test_hand_frame_axes_and_closing_directions(robot):
    theta = robot.theta_home
    T = robot.hand_pose(theta)
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)
    f = robot.closing_directions(theta)
    np.testing.assert_allclose(np.linalg.norm(f, axis=1), 1.0)
    # Every closing direction lies in the plane orthogonal to the approach axis.
    np.testing.assert_allclose(f @ T[:3, 0], 0.0, atol=1e-12)
    tips = robot.fingertip_positions(theta)
    assert tips.shape == (len(robot.metadata.fingertip_frames), 3)


def test_every_arm_joint_follows_its_position_actuator(robot):
    """A commanded step of 0.25 rad on every arm joint (towards mid-range) is reached within 0.01 rad."""
    model, data = _mujoco(robot)
    mujoco.mj_resetDataKeyframe(model, data, model.key(robot.metadata.home_keyframe).id)
    target = robot.theta_home.copy()
    lo, hi = robot.limits.lower[: robot.n_arm], robot.limits.upper[: robot.n_arm]
    home = target[: robot.n_arm]
    target[: robot.n_arm] = home + np.where(home < (lo + hi) / 2, 0.25, -0.25)
    for name, v in zip(robot.metadata.arm_actuators, target[: robot.n_arm], strict=True):
        data.ctrl[model.actuator(name).id] = v
    for _ in range(int(1.5 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    q = np.array([data.qpos[model.joint(j).qposadr[0]] for j in robot.metadata.arm_joints])
    np.testing.assert_allclose(q, target[: robot.n_arm], atol=0.01)


def _hand_frame_tips(robot, hand_values) -> np.ndarray:
    theta = robot.theta_home.copy()
    theta[robot.n_arm :] = hand_values
    T_inv = np.linalg.inv(robot.hand_pose(theta))
    return robot.fingertip_positions(theta) @ T_inv[:3, :3].T + T_inv[:3, 3]


def test_wam_barrett_apertures_are_the_ones_forward_kinematics_gives(wam):
    """hand.json's sizes follow from FK by the rules of robots/wam_barrett/README.md ("Apertures")."""
    meta = wam.metadata
    flex = np.linspace(0.0, 2.44, 245)
    tips = np.array([_hand_frame_tips(wam, [0.0, f, f, f]) for f in flex])  # (F, 3 fingertips, 3) hand frame
    gap = np.linalg.norm(tips[:, 0] - tips[:, 2], axis=1)  # finger 1 to finger 3 (spread 0)
    assert gap[0] > 0.30  # fully open (flex 0): the fingers lie flat, pointing outward
    lo, hi = meta.preshape["f1_flex"]
    assert lo == 0.0 and gap[flex <= hi].min() > 0.20  # every sampled pre-shape encloses a 20 cm object
    assert hi > flex[np.argmax(gap < 0.20)] - 0.1  # ... and the range is not much narrower than that
    pad = 0.0095  # distal link radius
    v = meta.enclosed_volume
    assert v.approach[0] == pytest.approx(0.0795 - 0.165, abs=1e-6)  # the palm surface
    assert v.approach[1] == pytest.approx(tips[:, :, 0].max() + pad, abs=0.002)  # furthest fingertip reach
    mid = np.argmin(np.abs(flex - (lo + hi) / 2))
    assert v.closing[1] == pytest.approx(abs(tips[mid, 2, 1]), abs=0.002)  # half gap at the middle pre-shape
    assert meta.max_finger_gap == pytest.approx(tips[:, :, 0].max() + pad, abs=0.002)
