"""The grasp-and-lift harness (DESIGN.md section 6): executes a grasp in MuJoCo and judges the lift.

Sequence: reach the pre-grasp (``arm`` mode: follow the given joint path, or a joint-space interpolation
from home; ``floating`` mode: the hand alone is placed there), approach along the hand's approach axis
(a guarded move, as on a real arm: it stops where the palm or an arm link presses on anything harder than
``guard_force``), close until the fingers stall (force-limited actuators), lift 10 cm in 1 s, hold 2 s.
Nothing holds the object but friction and the fingers.

Success: the object ends at least 5 cm above where it started and still touches the hand. Strict success
adds a slip below 5 cm and 15 degrees relative to the hand frame from the end of closing to the end of the
hold (the DexGraspBench thresholds). Failure reasons: ``unreachable``, ``approach_collision``,
``not_lifted``, ``dropped``, ``slipped``, ``sim_unstable``. Divergence is never an exception.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from kinematics import solve_ik
from sim.errors import SimError
from sim.mjcf import FLOATING_MOCAP
from sim.scene import Scene

__all__ = ["ContactRecord", "DisturbanceOutcome", "TrialConfig", "TrialOutcome", "run_disturbance_trial", "run_trial"]

FAILURE_REASONS = ("unreachable", "approach_collision", "not_lifted", "dropped", "slipped", "sim_unstable")


@dataclass(frozen=True)
class TrialConfig:
    """Timings (s), distances (m), thresholds of a trial. Defaults are DESIGN.md's."""

    approach_s: float = 0.5
    close_min_s: float = 0.3
    close_max_s: float = 1.5
    stall_velocity: float = 0.05  # closing-joint speed (rad/s or m/s) below which a finger has stalled
    stall_hold_s: float = 0.1
    lift_height: float = 0.10
    lift_s: float = 1.0
    hold_s: float = 2.0
    success_height: float = 0.05
    strict_translation: float = 0.05
    strict_rotation_deg: float = 15.0
    reach_speed: float = 1.5  # rad/s, largest joint speed along the reach path
    settle_s: float = 0.2
    max_speed: float = 200.0  # rad/s or m/s of any joint velocity; beyond it the simulation diverged
    disturbance_s: float = 2.0
    guard_force: float = 20.0  # N: the approach stops where the palm or arm presses harder than this


@dataclass(frozen=True)
class ContactRecord:
    """A hand-object contact at the end of closing (world frame; force in N along the normal)."""

    hand_geom: str
    object_geom: str
    position: tuple[float, float, float]
    normal: tuple[float, float, float]
    normal_force: float


@dataclass
class TrialOutcome:
    success: bool
    strict_success: bool
    failure_reason: str | None
    lift_height: float  # m, object z at the end minus at the start
    slip_translation: float  # m, object motion in the hand frame, end of closing -> end of hold
    slip_rotation_deg: float
    contacts: list[ContactRecord] = field(default_factory=list)
    arm_contacts: list[tuple[str, str]] = field(default_factory=list)
    mode: str = "floating"
    sim_time: float = 0.0
    wall_time: float = 0.0
    detail: str = ""

    def as_dict(self) -> dict:
        d = dict(self.__dict__)
        d["contacts"] = [c.__dict__ for c in self.contacts]
        return d


@dataclass
class DisturbanceOutcome:
    """DexGraspBench-like test: after closing and lifting, gravity off, the object's weight applied along
    each of +-x, +-y, +-z for 2 s; success when every direction keeps the slip under the strict thresholds."""

    success: bool
    per_direction: dict[str, tuple[float, float]]  # name -> (translation m, rotation deg)
    base: TrialOutcome


class _Unstable(Exception):
    pass


def _grasp_theta(grasp, robot) -> np.ndarray:
    theta = getattr(grasp, "theta", grasp)
    if theta is None:
        raise SimError("the grasp has no theta (a planner result with status 'no_grasp' cannot be executed)")
    return robot.check_theta(theta, "grasp.theta")


class _Run:
    """One trial's MuJoCo state and bookkeeping."""

    def __init__(self, scene: Scene, mode: str, cfg: TrialConfig, frames: list | None):
        import mujoco

        self.mj = mujoco
        self.scene, self.mode, self.cfg, self.frames = scene, mode, cfg, frames
        self.robot = scene.robot
        self.model = scene.model(mode)
        self.data = scene.initial_data(mode)
        m = self.model
        self.target_body = m.body(scene.objects[scene.target].body).id
        robot_geoms, hand_geoms, finger_geoms = set(), set(), set()
        fingers = set(self.robot.metadata.finger_bodies)
        hand_bodies = {self.robot.metadata.hand_root_body, *fingers}
        for g in range(m.ngeom):
            name = m.body(m.geom_bodyid[g]).name
            if m.geom_group[g] == 2:
                robot_geoms.add(g)
                if name in hand_bodies:
                    hand_geoms.add(g)
                if name in fingers:
                    finger_geoms.add(g)
        self.robot_geoms, self.hand_geoms, self.finger_geoms = robot_geoms, hand_geoms, finger_geoms
        self.arm_contacts: list[tuple[str, str]] = []
        meta = self.robot.metadata
        self.hand_act = [m.actuator(d.actuator).id for d in meta.hand_dofs]
        self.closing_joint = [m.joint(next(iter(d.joints))).dofadr[0] for d in meta.hand_dofs]
        self.arm_act = [m.actuator(a).id for a in meta.arm_actuators] if mode == "arm" else []
        self.mocap = m.body(FLOATING_MOCAP).mocapid[0] if mode == "floating" else -1
        self.hand_frame_body = m.body(meta.hand_frame).id
        self.steps = 0
        self.z0 = float(self.data.xpos[self.target_body][2])

    # -------------------------------------------------------------- stepping
    def step(self, n: int = 1, watch_arm: str | None = None) -> None:
        mj, m, d = self.mj, self.model, self.data
        for _ in range(n):
            mj.mj_step(m, d)
            self.steps += 1
            if watch_arm is not None and d.ncon:
                self._record_arm_contacts(watch_arm)
            if self.steps % 25 == 0:
                self._check_stable()

    def _check_stable(self) -> None:
        d = self.data
        if any(w.number for w in d.warning) or not np.all(np.isfinite(d.qpos)) or not np.all(np.isfinite(d.qvel)):
            raise _Unstable("MuJoCo warning or NaN")
        if np.abs(d.qvel).max(initial=0.0) > self.cfg.max_speed:
            raise _Unstable(f"a joint velocity exceeded max_speed ({np.abs(d.qvel).max():.0f})")

    def _record_arm_contacts(self, phase: str) -> None:
        m, d = self.model, self.data
        for c in d.contact[: d.ncon]:
            g1, g2 = int(c.geom1), int(c.geom2)
            r1, r2 = g1 in self.robot_geoms, g2 in self.robot_geoms
            if r1 == r2:
                continue
            rg, og = (g1, g2) if r1 else (g2, g1)
            if phase == "approach":
                if rg in self.hand_geoms:
                    continue  # the hand may touch things while it approaches; the arm may not
            pair = (m.geom(rg).name or f"geom{rg}", m.geom(og).name or f"geom{og}")
            if pair not in self.arm_contacts:
                self.arm_contacts.append(pair)

    def capture(self) -> None:
        if self.frames is None:
            return
        from sim.render import OrbitCamera, render_rgb

        target = self.data.xpos[self.target_body]
        cam = OrbitCamera(tuple(target + [0, 0, 0.05]), 0.75, azimuth=150.0, elevation=-20.0)
        self.frames.append(render_rgb(self.model, self.data, cam, 320, 240))

    # -------------------------------------------------------------- helpers
    def body_pose(self, body: int) -> np.ndarray:
        """``transform_<body>_to_world`` (4x4) of a MuJoCo body in the current state."""
        T = np.eye(4)
        T[:3, :3] = self.data.xmat[body].reshape(3, 3)
        T[:3, 3] = self.data.xpos[body]
        return T

    def hand_pose(self) -> np.ndarray:
        return self.body_pose(self.hand_frame_body)

    def object_pose(self) -> np.ndarray:
        return self.body_pose(self.target_body)

    def object_in_hand(self) -> np.ndarray:
        return np.linalg.inv(self.hand_pose()) @ self.object_pose()

    def hand_object_contacts(self) -> list[ContactRecord]:
        m, d = self.model, self.data
        out = []
        f6 = np.zeros(6)
        for k, c in enumerate(d.contact[: d.ncon]):
            g1, g2 = int(c.geom1), int(c.geom2)
            b1, b2 = m.geom_bodyid[g1], m.geom_bodyid[g2]
            if g1 in self.hand_geoms and b2 == self.target_body:
                hg, og = g1, g2
            elif g2 in self.hand_geoms and b1 == self.target_body:
                hg, og = g2, g1
            else:
                continue
            self.mj.mj_contactForce(m, d, k, f6)
            out.append(ContactRecord(m.geom(hg).name, m.geom(og).name, tuple(c.pos), tuple(c.frame[:3]), float(f6[0])))
        return out

    def robot_contact_force(self) -> float:
        """Total normal force (N) of the contacts between the robot's non-finger links and everything else
        (the fingers are force-limited and yield by themselves)."""
        m, d = self.model, self.data
        total = 0.0
        f6 = np.zeros(6)
        rigid = self.robot_geoms - self.finger_geoms
        for k in range(d.ncon):
            c = d.contact[k]
            g1, g2 = int(c.geom1), int(c.geom2)
            if (g1 in rigid and g2 not in self.robot_geoms) or (g2 in rigid and g1 not in self.robot_geoms):
                self.mj.mj_contactForce(m, d, k, f6)
                total += f6[0]
        return total

    def guard_tripped(self) -> bool:
        """The approach is a guarded move: it stops where the hand presses harder than ``guard_force``."""
        return self.data.ncon > 0 and self.robot_contact_force() > self.cfg.guard_force

    def close(self) -> None:
        """Drive the closing hand dofs to their closed values until every finger stalls."""
        cfg, meta = self.cfg, self.robot.metadata
        for a, dof in zip(self.hand_act, meta.hand_dofs, strict=True):
            if dof.closing:
                self.data.ctrl[a] = dof.closed
        dt = self.model.opt.timestep
        still = 0.0
        t = 0.0
        closing = [j for j, dof in zip(self.closing_joint, meta.hand_dofs, strict=True) if dof.closing]
        while t < cfg.close_max_s:
            self.step(5)
            t += 5 * dt
            if np.all(np.abs(self.data.qvel[closing]) < cfg.stall_velocity):
                still += 5 * dt
            else:
                still = 0.0
            if t >= cfg.close_min_s and still >= cfg.stall_hold_s:
                break


def _slip(T_close: np.ndarray, T_end: np.ndarray) -> tuple[float, float]:
    dT = np.linalg.inv(T_close) @ T_end
    trans = float(np.linalg.norm(T_end[:3, 3] - T_close[:3, 3]))
    cos = np.clip((np.trace(dT[:3, :3]) - 1) / 2, -1.0, 1.0)
    return trans, float(np.degrees(np.arccos(cos)))


def _smooth(s: float) -> float:
    return s * s * (3 - 2 * s)


def run_trial(
    scene: Scene,
    grasp,
    path=None,
    mode: str = "arm",
    config: TrialConfig | None = None,
    strip_path=None,
) -> TrialOutcome:
    """Execute ``grasp`` (an object with ``theta``, e.g. a GraspResult, or a theta array) in ``scene``.

    ``path``: joint waypoints ``(K, n_arm)`` or ``(K, dof)`` from the robot's home to the pre-grasp (arm
    mode); default a joint-space interpolation from home. ``strip_path``: write a PNG strip of the trial.
    """
    cfg = config or TrialConfig()
    if mode not in ("arm", "floating"):
        raise SimError(f"mode must be 'arm' or 'floating'; got {mode!r}")
    robot = scene.robot
    theta = _grasp_theta(grasp, robot)
    frames: list | None = [] if strip_path is not None else None
    t_wall = time.perf_counter()
    run = _Run(scene, mode, cfg, frames)
    outcome = _execute(run, theta, path)
    outcome.wall_time = time.perf_counter() - t_wall
    outcome.sim_time = run.steps * run.model.opt.timestep
    outcome.arm_contacts = run.arm_contacts
    if frames:
        from sim.render import save_png

        save_png(np.concatenate(frames, axis=1), strip_path)
    return outcome


def _fail(reason: str, detail: str = "", mode: str = "arm") -> TrialOutcome:
    return TrialOutcome(False, False, reason, 0.0, 0.0, 0.0, mode=mode, detail=detail)


def _execute(run: _Run, theta: np.ndarray, path) -> TrialOutcome:
    robot, cfg, d = run.robot, run.cfg, run.data
    meta = robot.metadata
    T_grasp_hand = robot.hand_pose(theta)
    approach = T_grasp_hand[:3, 0]
    T_root_grasp = robot.frame_pose(theta, meta.hand_root_body)
    hand_values = theta[robot.n_arm :].copy()
    dt = run.model.opt.timestep
    try:
        if run.mode == "floating":
            T_pre = T_root_grasp.copy()
            T_pre[:3, 3] -= meta.pregrasp_standoff * approach
            _set_mocap(run, T_pre, teleport=True)
            for a, v in zip(run.hand_act, hand_values, strict=True):
                d.ctrl[a] = v
            _set_hand_qpos(run, hand_values)
            run.mj.mj_forward(run.model, d)
            run.capture()
            n = max(1, int(cfg.approach_s / dt))
            for k in range(n):
                s = _smooth((k + 1) / n)
                T = T_pre.copy()
                T[:3, 3] = T_pre[:3, 3] + s * (T_root_grasp[:3, 3] - T_pre[:3, 3])
                _set_mocap(run, T)
                run.step(1)
                if k % 5 == 0 and run.guard_tripped():
                    _set_mocap(run, _hand_root_pose(run))  # stop where the hand is
                    break
        else:
            T_pre = T_grasp_hand.copy()
            T_pre[:3, 3] -= meta.pregrasp_standoff * approach
            ik = solve_ik(robot, T_pre, hand=hand_values, theta_init=theta, position_tolerance=1e-3,
                          rotation_tolerance=1e-2)  # fmt: skip
            if not ik.success:
                return _fail("unreachable", f"no IK for the pre-grasp (error {ik.position_error:.3f} m)")
            if not robot.limits.contains(theta):
                return _fail("unreachable", "the grasp configuration leaves the joint limits")
            waypoints = _waypoints(robot, path, ik.theta)
            for a, v in zip(run.hand_act, hand_values, strict=True):
                d.ctrl[a] = v
            run.capture()
            _follow(run, waypoints, watch="reach")
            run.step(int(cfg.settle_s / dt), watch_arm="reach")
            if run.arm_contacts:
                return _fail("approach_collision", f"contacts while reaching: {run.arm_contacts[:3]}")
            _follow(run, [ik.theta[: robot.n_arm], theta[: robot.n_arm]], watch="approach",
                    duration=cfg.approach_s, guarded=True)  # fmt: skip
            run.step(int(0.3 / dt), watch_arm="approach")
            if run.arm_contacts:
                return _fail("approach_collision", f"arm contacts while approaching: {run.arm_contacts[:3]}")
        run.capture()
        run.close()
        run.capture()
        contacts = run.hand_object_contacts()
        T_close = run.object_in_hand()
        max_rise = 0.0
        n = max(1, int(cfg.lift_s / dt))
        if run.mode == "floating":
            T0 = _get_mocap(run)
            for k in range(n):
                T = T0.copy()
                T[2, 3] += cfg.lift_height * _smooth((k + 1) / n)
                _set_mocap(run, T)
                run.step(1)
                max_rise = max(max_rise, d.xpos[run.target_body][2] - run.z0)
        else:
            T_lift = T_grasp_hand.copy()
            T_lift[2, 3] += cfg.lift_height
            closed = np.array([d.ctrl[a] for a in run.hand_act])
            ik = solve_ik(robot, T_lift, hand=closed, theta_init=theta, position_tolerance=1e-3,
                          rotation_tolerance=1e-2)  # fmt: skip
            start = np.array([d.ctrl[a] for a in run.arm_act])
            for k in range(n):
                s = _smooth((k + 1) / n)
                for a, q0, q1 in zip(run.arm_act, start, ik.theta[: robot.n_arm], strict=True):
                    d.ctrl[a] = q0 + s * (q1 - q0)
                run.step(1)
                max_rise = max(max_rise, d.xpos[run.target_body][2] - run.z0)
        run.capture()
        for _ in range(int(cfg.hold_s / dt) // 25):
            run.step(25)
            max_rise = max(max_rise, d.xpos[run.target_body][2] - run.z0)
        run.capture()
    except _Unstable as exc:
        return _fail("sim_unstable", str(exc), run.mode)
    lift = float(d.xpos[run.target_body][2] - run.z0)
    in_hand = bool(run.hand_object_contacts())
    trans, rot = _slip(T_close, run.object_in_hand())
    success = lift >= cfg.success_height and in_hand
    strict = success and trans < cfg.strict_translation and rot < cfg.strict_rotation_deg
    if success:
        reason = None
    elif in_hand:
        reason = "slipped"
    elif max_rise >= 0.02:
        reason = "dropped"
    else:
        reason = "not_lifted"
    return TrialOutcome(success, strict, reason, lift, trans, rot, contacts, mode=run.mode)


def _waypoints(robot, path, theta_pre) -> list[np.ndarray]:
    n_arm = robot.n_arm
    if path is None:
        return [robot.theta_home[:n_arm], theta_pre[:n_arm]]
    P = np.asarray(path, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (n_arm, robot.dof) or len(P) < 2:
        raise SimError(f"path must be (K >= 2, {n_arm}) or (K, {robot.dof}) joint waypoints; got {P.shape}")
    P = P[:, :n_arm]
    if not np.allclose(P[-1], theta_pre[:n_arm], atol=0.05):
        P = np.vstack([P, theta_pre[:n_arm]])
    return list(P)


def _follow(run: _Run, waypoints, watch: str, duration: float | None = None, guarded: bool = False) -> None:
    dt = run.model.opt.timestep
    d = run.data
    for q0, q1 in zip(waypoints[:-1], waypoints[1:], strict=True):
        span = float(np.abs(np.asarray(q1) - q0).max())
        T = duration if duration is not None else max(0.2, span / run.cfg.reach_speed)
        n = max(1, int(T / dt))
        for k in range(n):
            s = _smooth((k + 1) / n)
            for a, a0, a1 in zip(run.arm_act, q0, q1, strict=True):
                d.ctrl[a] = a0 + s * (a1 - a0)
            run.step(1, watch_arm=watch)
            if guarded and k % 5 == 0 and run.guard_tripped():
                m = run.model
                for a, j in zip(run.arm_act, run.robot.metadata.arm_joints, strict=True):
                    d.ctrl[a] = d.qpos[m.joint(j).qposadr[0]]  # stop where the arm is
                return


def _set_mocap(run: _Run, T: np.ndarray, teleport: bool = False) -> None:
    """Move the mocap target; with ``teleport`` also put the (welded) hand there, at rest."""
    q = np.empty(4)
    run.mj.mju_mat2Quat(q, T[:3, :3].reshape(9))
    run.data.mocap_pos[run.mocap] = T[:3, 3]
    run.data.mocap_quat[run.mocap] = q
    if teleport:
        j = run.model.joint(f"{FLOATING_MOCAP}/free")
        run.data.qpos[j.qposadr[0] : j.qposadr[0] + 7] = np.r_[T[:3, 3], q]
        run.data.qvel[j.dofadr[0] : j.dofadr[0] + 6] = 0.0


def _hand_root_pose(run: _Run) -> np.ndarray:
    return run.body_pose(run.model.body(run.robot.metadata.hand_root_body).id)


def _get_mocap(run: _Run) -> np.ndarray:
    T = np.eye(4)
    m = np.empty(9)
    run.mj.mju_quat2Mat(m, run.data.mocap_quat[run.mocap])
    T[:3, :3] = m.reshape(3, 3)
    T[:3, 3] = run.data.mocap_pos[run.mocap]
    return T


def _set_hand_qpos(run: _Run, hand_values: np.ndarray) -> None:
    m, d = run.model, run.data
    for dof, v in zip(run.robot.metadata.hand_dofs, hand_values, strict=True):
        for j, c in dof.joints.items():
            d.qpos[m.joint(j).qposadr[0]] = c * v


def run_disturbance_trial(scene: Scene, grasp, config: TrialConfig | None = None) -> DisturbanceOutcome:
    """Floating-hand disturbance protocol (see :class:`DisturbanceOutcome`)."""
    cfg = config or TrialConfig()
    robot = scene.robot
    theta = _grasp_theta(grasp, robot)
    run = _Run(scene, "floating", cfg, None)
    base = _execute(run, theta, None)
    if base.failure_reason in ("sim_unstable",) or not base.success:
        return DisturbanceOutcome(False, {}, base)
    mj, m, d = run.mj, run.model, run.data
    state = _save(run)
    weight = float(m.body_subtreemass[run.target_body]) * 9.81
    results = {}
    saved_gravity = m.opt.gravity.copy()
    try:
        m.opt.gravity[:] = 0.0
        for name, axis in (("+x", 0), ("-x", 0), ("+y", 1), ("-y", 1), ("+z", 2), ("-z", 2)):
            _restore(run, state)
            T0 = run.object_in_hand()
            f = np.zeros(6)
            f[axis] = weight if name[0] == "+" else -weight
            d.xfrc_applied[run.target_body] = f
            try:
                run.step(int(cfg.disturbance_s / m.opt.timestep))
                results[name] = _slip(T0, run.object_in_hand())
            except _Unstable:
                results[name] = (float("inf"), float("inf"))
            d.xfrc_applied[run.target_body] = 0.0
    finally:
        m.opt.gravity[:] = saved_gravity
    ok = all(t < cfg.strict_translation and r < cfg.strict_rotation_deg for t, r in results.values())
    del mj
    return DisturbanceOutcome(ok, results, base)


def _save(run: _Run):
    d = run.data
    return (d.qpos.copy(), d.qvel.copy(), d.act.copy(), d.ctrl.copy(), d.mocap_pos.copy(), d.mocap_quat.copy(),
            d.time)  # fmt: skip


def _restore(run: _Run, state) -> None:
    d = run.data
    d.qpos[:], d.qvel[:], d.act[:], d.ctrl[:], d.mocap_pos[:], d.mocap_quat[:], d.time = state
    run.mj.mj_forward(run.model, d)
