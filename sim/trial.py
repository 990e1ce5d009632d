"""One trial of the harness: its settings, its MuJoCo state and stepping, and its judge.

The executors (:mod:`sim.execute_arm`, :mod:`sim.execute_floating`) move the robot; everything they share
lives here: :class:`TrialRun` (the model, the data, which geoms are the robot's, the hand's and the
fingers', stepping with the stability check, contact bookkeeping, the approach guard, the hand's pre-shape
and closing) and :func:`judge` (success, strict success, slip, the failure reason).

Failure reasons (:data:`FAILURE_REASONS`; a :class:`TrialOutcome` with any other is refused):

- ``unreachable``: the plan leaves the robot's joint limits (arm mode: ``theta``, ``theta_pregrasp`` or a
  waypoint of ``path``); nothing moved.
- ``approach_collision``: the plan itself collides. On the reach along ``plan.path`` (and the settle at
  the pre-grasp) any contact between a robot geom (arm, palm or finger) and anything not the robot; during
  the straight approach a contact of an *arm* link (not the palm, not a finger). The hand touching things
  on the approach is the guard's business (it stops the approach), not a failure. The trial stops there.
- ``pushed_away``: the hand pushed the target away instead of lifting it: the object never rose 2 cm, and
  either its origin had moved more than ``TrialConfig.pushed_distance`` (2 cm) by the start of closing, or
  it ended below the table top (z < 0: the world origin is the centre of the table top), i.e. it was
  pushed off the table, by the approach or by the closing fingers. A target below the table top already
  at the end of the approach ends the trial there. (A pushed object that still lifts is a success; one
  lifted and lost is ``dropped`` or ``slipped``.)
- ``not_lifted``: closed and lifted, the object never rose 2 cm.
- ``dropped``: the object rose at least 2 cm at some moment but ended out of the hand.
- ``slipped``: the object is still in the hand at the end but less than 5 cm above its start.
- ``sim_unstable``: a MuJoCo warning, NaN, or a joint speed above ``TrialConfig.max_speed``.

Robust success (:data:`JUDGE_VERSION` 2): a trial that lifts and holds is then disturbed in the mode it ran
in (:func:`disturb`): from the state at the end of the hold, for each of +-x, +-y, +-z in turn, the target's
weight is cancelled and a force of its weight (1 g) applied along that direction for ``disturbance_s``; the
grasp holds when, in every direction, the target still touches the hand and moved less than the strict
thresholds (5 cm, 15 degrees) relative to it. ``hold_penetration`` is the median over the hold of the deepest
hand-object penetration (m).

Divergence is never an exception; a malformed input (not a plan, wrong sizes) is a :class:`SimError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim.errors import SimError
from sim.mujoco_state import body_pose, set_hand_qpos
from sim.scene import Scene

__all__ = [
    "DISTURBANCE_DIRECTIONS",
    "FAILURE_REASONS",
    "JUDGE_VERSION",
    "TABLE_TOP_Z",
    "ApproachEnd",
    "ContactRecord",
    "EarlyEnd",
    "Executor",
    "SimUnstable",
    "TrialConfig",
    "TrialOutcome",
    "TrialRun",
    "disturb",
    "judge",
    "pose_error",
    "restore_state",
    "save_state",
    "slip",
    "smoothstep",
]

FAILURE_REASONS = (
    "unreachable",
    "approach_collision",
    "pushed_away",
    "not_lifted",
    "dropped",
    "slipped",
    "sim_unstable",
)
#: The judge's version, recorded in every result: 1 = lift and hold; 2 = stiff contacts
#: (:class:`sim.physics.PhysicsConfig`), the hold's penetration and the robust (disturbed) success.
JUDGE_VERSION = 2
#: The disturbance directions (world frame) of :func:`disturb`, each the unit vector of a force of the target's weight.
DISTURBANCE_DIRECTIONS = {
    "+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0), "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0),
}  # fmt: skip
TABLE_TOP_Z = 0.0  # m: the world origin is the centre of the table top (sim.layout)
DROPPED_RISE = 0.02  # m: an object that rose this much at some moment and ended out of the hand was dropped


@dataclass(frozen=True)
class TrialConfig:
    """Timings (s), distances (m), speeds, thresholds (N) of a trial. Defaults are docs/harness.md's."""

    preshape_max_s: float = 1.0  # the fingers go to the plan's pre-shape at home before the reach (at most this)
    reach_speed: float = 1.5  # rad/s (m/s): largest joint speed on the reach and in the differential IK
    settle_s: float = 0.2  # at the pre-grasp after the reach
    approach_s: float = 0.5  # the straight approach (pre-grasp -> grasp), time of the whole line
    approach_settle_s: float = 0.2  # after the approach (or the guard's stop), before closing
    ik_tick_s: float = 0.01  # control period of the Cartesian tracking (differential IK), a multiple of the timestep
    guard_force: float = 20.0  # N: the approach stops where the robot's contacts press harder than this in total
    stall_velocity: float = 0.05  # hand-joint speed (rad/s or m/s) below which the pre-shape has settled
    lift_height: float = 0.10
    lift_s: float = 1.0
    hold_s: float = 2.0
    success_height: float = 0.05
    strict_translation: float = 0.05
    strict_rotation_deg: float = 15.0
    pushed_distance: float = 0.02  # m: the target moved more than this before closing -> pushed_away
    max_speed: float = 200.0  # rad/s or m/s of any joint velocity; beyond it the simulation diverged
    disturbance_s: float = 2.0  # [s] per direction of the robust test
    disturb: bool = True  # run the 6-direction disturbance after a successful hold (robust success)
    grip_force: float | None = None  # [N] the finger drives' stall force; None: the hand metadata's drive
    # how the fingers hold after closing ("position" or "torque", ``kinematics.metadata.FingerDrive.hold``); None: the
    # hand metadata's drive
    hold: str | None = None

    def validate(self) -> TrialConfig:
        from kinematics.metadata import HOLD_MODES

        for name, value in self.__dict__.items():
            if name == "disturb":
                if not isinstance(value, bool):
                    raise SimError(f"TrialConfig.disturb must be True or False; got {value!r}")
                continue
            if name == "hold":
                if value is not None and value not in HOLD_MODES:
                    raise SimError(f"TrialConfig.hold must be None or one of {', '.join(HOLD_MODES)}; got {value!r}")
                continue
            if name == "grip_force" and value is None:
                continue
            if isinstance(value, bool) or not np.isfinite(value) or value <= 0:
                raise SimError(f"TrialConfig.{name} must be a positive finite number; got {value!r}")
        return self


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
    """What a trial did. Lengths in m, angles in degrees, times in s.

    ``hand_position_error`` / ``hand_rotation_error_deg``: the hand frame in MuJoCo at the end of the
    approach (after the guard's stop or the full line, and the settle) against ``plan.transform_hand_to_world``
    (NaN when the trial ended before the approach). ``approach_fraction``: how far along the straight approach
    the hand was commanded when it stopped (1.0: the whole line; less: the guard stopped it).
    ``object_displacement_before_close``: how far the target's origin moved from the start of the trial to the
    start of closing. ``slip_*``: the object's motion relative to the hand from the end of closing to the end
    of the hold. ``grasp_family``: how the closed hand held the target (:func:`sim.grasp_family.classify_grasp`:
    ``enclose``, ``rim_pinch``, ``side``, or ``none`` where nothing is held between opposing contacts); empty
    when the trial ended before the end of closing.
    """

    success: bool
    strict_success: bool
    failure_reason: str | None
    lift_height: float  # m, object z at the end minus at the start
    slip_translation: float  # m
    slip_rotation_deg: float
    contacts: list[ContactRecord] = field(default_factory=list)
    arm_contacts: list[tuple[str, str]] = field(default_factory=list)  # (robot geom, other geom) that failed it
    mode: str = "floating"
    hand_position_error: float = float("nan")
    hand_rotation_error_deg: float = float("nan")
    approach_fraction: float = float("nan")
    guard_stopped: bool = False
    object_displacement_before_close: float = float("nan")
    sim_time: float = 0.0
    wall_time: float = 0.0
    detail: str = ""
    hold_penetration: float = float("nan")  # m: median over the hold of the deepest hand-object penetration
    robust_success: bool = False  # lifted, held, and held through every direction of the disturbance
    disturbance: dict[str, tuple[float, float]] = field(default_factory=dict)  # direction -> (slip m, slip deg)
    grasp_family: str = ""  # the executed grasp's family at the end of closing (sim.grasp_family); "": not closed

    def __post_init__(self) -> None:
        if self.failure_reason is not None and self.failure_reason not in FAILURE_REASONS:
            raise SimError(f"unknown failure reason {self.failure_reason!r}; known: {', '.join(FAILURE_REASONS)}")
        if self.success == (self.failure_reason is not None):
            raise SimError(f"a trial succeeds exactly when it has no failure reason; got {self.failure_reason!r}")
        if self.mode not in ("arm", "floating"):
            raise SimError(f"mode must be 'arm' or 'floating'; got {self.mode!r}")
        if self.robust_success and not self.success:
            raise SimError("a trial is a robust success only if it is a success")

    def as_dict(self) -> dict:
        d = dict(self.__dict__)
        d["contacts"] = [c.__dict__ for c in self.contacts]
        return d


class SimUnstable(Exception):
    """Raised inside a trial when the simulation diverged; the trial ends as ``sim_unstable``."""


def smoothstep(s: float) -> float:
    """Smoothstep on [0, 1]: zero speed at both ends."""
    return s * s * (3 - 2 * s)


def slip(T_close: np.ndarray, T_end: np.ndarray) -> tuple[float, float]:
    """(translation m, rotation deg) between two poses of the object in the hand frame."""
    return pose_error(T_close, T_end)


def pose_error(T_a: np.ndarray, T_b: np.ndarray) -> tuple[float, float]:
    """(distance in m between the origins, rotation angle in degrees) between two 4x4 poses."""
    trans = float(np.linalg.norm(T_b[:3, 3] - T_a[:3, 3]))
    cos = np.clip((np.trace(T_a[:3, :3].T @ T_b[:3, :3]) - 1) / 2, -1.0, 1.0)
    return trans, float(np.degrees(np.arccos(cos)))


class TrialRun:
    """One trial's MuJoCo model and data, and what every executor needs to act and to watch.

    Geom sets: ``robot_geoms`` (every geom of the robot, group ``ROBOT_GROUP``), ``hand_geoms`` (the palm's
    and the fingers': bodies ``hand_root_body`` and ``finger_bodies`` of the hand metadata), ``finger_geoms``.
    """

    def __init__(self, scene: Scene, mode: str, cfg: TrialConfig, frames: list | None):
        import mujoco

        from sim.sensors import ROBOT_GROUP

        self.mj = mujoco
        self.scene, self.mode, self.cfg, self.frames = scene, mode, cfg, frames
        self.robot = scene.robot
        self.model = scene.model(mode)
        self.data = scene.initial_data(mode)
        m = self.model
        meta = self.robot.metadata
        self.target_body = m.body(scene.objects[scene.target].body).id
        robot_geoms, hand_geoms, finger_geoms = set(), set(), set()
        fingers = set(meta.finger_bodies)
        hand_bodies = {meta.hand_root_body, *fingers}
        for g in range(m.ngeom):
            name = m.body(m.geom_bodyid[g]).name
            if m.geom_group[g] == ROBOT_GROUP:
                robot_geoms.add(g)
                if name in hand_bodies:
                    hand_geoms.add(g)
                if name in fingers:
                    finger_geoms.add(g)
        self.robot_geoms, self.hand_geoms, self.finger_geoms = robot_geoms, hand_geoms, finger_geoms
        self.robot_mask = np.zeros(m.ngeom, dtype=bool)  # per geom: the robot's
        self.robot_mask[list(robot_geoms)] = True
        self.arm_mask = self.robot_mask.copy()  # per geom: the robot's but not the hand's
        self.arm_mask[list(hand_geoms)] = False
        self._hand_mask = np.zeros(m.ngeom, dtype=bool)  # per geom: the palm's or a finger's
        self._hand_mask[list(hand_geoms)] = True
        self.failing_contacts: list[tuple[str, str]] = []
        self.hand_act = [m.actuator(d.actuator).id for d in meta.hand_dofs]
        self.closing_dof = [m.joint(next(iter(d.joints))).dofadr[0] for d in meta.hand_dofs]
        self.arm_act = [m.actuator(a).id for a in meta.arm_actuators] if mode == "arm" else []
        self.arm_qpos = [m.joint(j).qposadr[0] for j in meta.arm_joints] if mode == "arm" else []
        self.hand_frame_body = m.body(meta.hand_frame).id
        self.hand_root_body = m.body(meta.hand_root_body).id
        self.steps = 0
        self._torque_hold = None  # the HandDrive whose ``hold`` runs before every step, once a torque-held hand closed
        self.p0 = self.data.xpos[self.target_body].copy()
        self.z0 = float(self.p0[2])

    @property
    def dt(self) -> float:
        return float(self.model.opt.timestep)

    # -------------------------------------------------------------- stepping
    def step(self, n: int = 1, watch: str | None = None) -> None:
        """Advance ``n`` physics steps. ``watch``: ``"reach"`` records every robot contact with the rest of the
        scene, ``"approach"`` those of the arm's (non-hand) links; either ends the trial as
        ``approach_collision``."""
        mj, m, d = self.mj, self.model, self.data
        for _ in range(n):
            if self._torque_hold is not None:
                self._torque_hold.hold(d)
            mj.mj_step(m, d)
            self.steps += 1
            if watch is not None and d.ncon:
                self._record_failing_contacts(watch)
            if self.steps % 25 == 0:
                self._check_stable()

    def _check_stable(self) -> None:
        d = self.data
        if d.warning.number.any() or not np.all(np.isfinite(d.qpos)) or not np.all(np.isfinite(d.qvel)):
            raise SimUnstable("MuJoCo warning or NaN")
        if np.abs(d.qvel).max(initial=0.0) > self.cfg.max_speed:
            raise SimUnstable(f"a joint velocity exceeded max_speed ({np.abs(d.qvel).max():.0f})")

    def _cross_contacts(self) -> np.ndarray:
        """Indices of the current contacts between a robot geom and a geom that is not the robot's."""
        c = self.data.contact
        return np.flatnonzero(self.robot_mask[c.geom1] != self.robot_mask[c.geom2])

    def _record_failing_contacts(self, phase: str) -> None:
        c = self.data.contact
        g1, g2 = c.geom1, c.geom2
        # on the approach only the arm's links fail a trial: the hand touching things is the guard's business
        mask = self.robot_mask if phase == "reach" else self.arm_mask
        hit = np.flatnonzero((mask[g1] & ~self.robot_mask[g2]) | (mask[g2] & ~self.robot_mask[g1]))
        m = self.model
        for k in hit:
            a, b = int(g1[k]), int(g2[k])
            rg, og = (a, b) if self.robot_mask[a] else (b, a)
            pair = (m.geom(rg).name or f"geom{rg}", m.geom(og).name or f"geom{og}")
            if pair not in self.failing_contacts:
                self.failing_contacts.append(pair)

    def capture(self) -> None:
        """Add a picture of this moment to the trial's strip (when one was asked for)."""
        if self.frames is None:
            return
        from sim.render import OrbitCamera, render_rgb

        target = self.data.xpos[self.target_body]
        cam = OrbitCamera(tuple(target + [0, 0, 0.05]), 0.75, azimuth=150.0, elevation=-20.0)
        self.frames.append(render_rgb(self.model, self.data, cam, 320, 240))

    # -------------------------------------------------------------- state
    def body_pose(self, body: int) -> np.ndarray:
        """``transform_<body>_to_world`` (4x4) of a MuJoCo body in the current state."""
        return body_pose(self.data, body)

    def hand_pose(self) -> np.ndarray:
        """``transform_hand_to_world``: the hand frame (metadata ``hand_frame``) in MuJoCo now."""
        return self.body_pose(self.hand_frame_body)

    def object_pose(self) -> np.ndarray:
        return self.body_pose(self.target_body)

    def object_in_hand(self) -> np.ndarray:
        return np.linalg.inv(self.hand_pose()) @ self.object_pose()

    def object_displacement(self) -> float:
        """m: how far the target's origin is from where it started."""
        return float(np.linalg.norm(self.data.xpos[self.target_body] - self.p0))

    def arm_q(self) -> np.ndarray:
        """The arm's joint positions now (arm mode)."""
        return self.data.qpos[self.arm_qpos].copy()

    def set_arm_ctrl(self, q_arm) -> None:
        for a, v in zip(self.arm_act, q_arm, strict=True):
            self.data.ctrl[a] = v

    def arm_ctrl(self) -> np.ndarray:
        return np.array([self.data.ctrl[a] for a in self.arm_act])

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

    def hand_object_penetration(self) -> float:
        """m: the deepest penetration among the current hand-target contacts (0 without one)."""
        m, d = self.model, self.data
        n = d.ncon
        if n == 0:
            return 0.0
        c = d.contact
        g1, g2, dist = c.geom1[:n], c.geom2[:n], c.dist[:n]
        hand = self._hand_mask[g1] & (m.geom_bodyid[g2] == self.target_body)
        hand |= self._hand_mask[g2] & (m.geom_bodyid[g1] == self.target_body)
        return float(max(0.0, -dist[hand].min())) if hand.any() else 0.0

    # -------------------------------------------------------------- the guard
    def robot_contact_force(self) -> float:
        """N: total normal force of the contacts between any robot geom (arm, palm, fingers) and anything
        that is not the robot."""
        m, d = self.model, self.data
        total = 0.0
        f6 = np.zeros(6)
        for k in self._cross_contacts():
            self.mj.mj_contactForce(m, d, int(k), f6)
            total += f6[0]
        return total

    def guard_tripped(self) -> bool:
        """The approach is a guarded move: it stops where the robot presses harder than ``guard_force``."""
        return self.data.ncon > 0 and self.robot_contact_force() > self.cfg.guard_force

    # -------------------------------------------------------------- the hand
    def set_hand_ctrl(self, hand_values) -> None:
        for a, v in zip(self.hand_act, hand_values, strict=True):
            self.data.ctrl[a] = v

    def set_hand_qpos(self, hand_values) -> None:
        """Put the hand joints at ``hand_values`` (theta's hand part, couplings and their offsets applied), at
        rest."""
        set_hand_qpos(self.model, self.data, self.robot, hand_values)

    def preshape_hand(self, hand_values, watch: str | None = None) -> None:
        """Drive the hand to the plan's pre-shape (theta's hand part) and wait until it is there (at most
        ``preshape_max_s``); the fingers keep this shape through the reach and the approach."""
        target = np.asarray(hand_values, dtype=float)
        self.set_hand_ctrl(target)
        qadr = [self.model.joint(next(iter(d.joints))).qposadr[0] for d in self.robot.metadata.hand_dofs]
        t = 0.0
        while t < self.cfg.preshape_max_s:
            if np.all(np.abs(self.data.qpos[qadr] - target) < 0.02) and np.all(
                np.abs(self.data.qvel[self.closing_dof]) < self.cfg.stall_velocity
            ):
                break
            self.step(5, watch=watch)
            t += 5 * self.dt

    def close_hand(self) -> None:
        """Close the hand with its finger drives (:mod:`sim.finger_drive`: the real drives' closing speed,
        TorqueSwitch breakaway and holding). How each finger stopped, the peak finger speed and the closing time are
        kept in ``self.close_report`` (a :class:`sim.finger_drive.CloseReport`). Where the hold is "torque"
        (``cfg.hold``, else the hand metadata's ``drive.hold``), every later :meth:`step` first calls the drive's
        :meth:`~sim.finger_drive.HandDrive.hold`."""
        from sim.finger_drive import HandDrive

        drive = HandDrive(self.model, self.robot)
        if self.cfg.grip_force is not None:
            drive.set_stall_force(self.cfg.grip_force)
        self.close_report = drive.close(self.data, self.step)
        if (self.cfg.hold or drive.drive.hold) == "torque":
            self._torque_hold = drive


@dataclass(frozen=True)
class EarlyEnd:
    """A trial that ends before closing: its failure reason and what happened."""

    reason: str
    detail: str = ""


@dataclass(frozen=True)
class ApproachEnd:
    """Where the straight approach ended: ``fraction`` of the line commanded (1.0: all of it), and whether
    the guard stopped it."""

    fraction: float
    guard_stopped: bool


class Executor:
    """How one mode moves the robot through a plan. Each mode is one small subclass in its own module
    (:mod:`sim.execute_arm`, :mod:`sim.execute_floating`); the sequence and the judge are shared
    (:func:`sim.harness.run_trial`)."""

    mode: str = ""

    def reach(self, run: TrialRun, plan) -> EarlyEnd | None:
        """Bring the hand to the plan's pre-grasp, fingers at the plan's pre-shape."""
        raise NotImplementedError

    def approach(self, run: TrialRun, plan) -> ApproachEnd | EarlyEnd:
        """The straight guarded approach from the pre-grasp to ``plan.transform_hand_to_world``, and a settle."""
        raise NotImplementedError

    def lift(self, run: TrialRun) -> float:
        """Lift the hand ``lift_height`` in ``lift_s``; returns the largest rise of the target seen (m)."""
        raise NotImplementedError


def judge(run: TrialRun, T_obj_in_hand_closed: np.ndarray, max_rise: float, moved_before_close: bool) -> TrialOutcome:
    """The verdict at the end of the hold (see the module docstring for the reasons and their order).

    ``moved_before_close``: the target had moved more than ``pushed_distance`` by the start of closing."""
    cfg = run.cfg
    z = float(run.data.xpos[run.target_body][2])
    lift = z - run.z0
    pushed = moved_before_close or z < TABLE_TOP_Z
    in_hand = bool(run.hand_object_contacts())
    trans, rot = slip(T_obj_in_hand_closed, run.object_in_hand())
    success = lift >= cfg.success_height and in_hand
    strict = success and trans < cfg.strict_translation and rot < cfg.strict_rotation_deg
    if success:
        reason = None
    elif in_hand:
        reason = "slipped"
    elif max_rise >= DROPPED_RISE:
        reason = "dropped"
    elif pushed:
        reason = "pushed_away"
    else:
        reason = "not_lifted"
    return TrialOutcome(success, strict, reason, lift, trans, rot, mode=run.mode)


def disturb(run: TrialRun) -> tuple[bool, dict[str, tuple[float, float]]]:
    """The 6-direction disturbance from the current state (the end of the hold; see the module docstring).

    Each direction starts from that state; the state is restored afterwards. Returns (held in every
    direction, per direction the target's motion relative to the hand: (m, degrees); inf where the
    simulation diverged or the target left the hand)."""
    m, d, cfg = run.model, run.data, run.cfg
    state = save_state(d)
    body = run.target_body
    weight = float(m.body_subtreemass[body]) * float(np.linalg.norm(m.opt.gravity))
    cancel = -float(m.body_subtreemass[body]) * np.asarray(m.opt.gravity, dtype=float)
    out: dict[str, tuple[float, float]] = {}
    held = True
    try:
        for name, direction in DISTURBANCE_DIRECTIONS.items():
            restore_state(run, state)
            T0 = run.object_in_hand()
            d.xfrc_applied[body, :3] = cancel + weight * np.asarray(direction)
            try:
                run.step(int(round(cfg.disturbance_s / run.dt)))
                trans, rot = slip(T0, run.object_in_hand())
                if not run.hand_object_contacts():
                    trans, rot = float("inf"), float("inf")
            except SimUnstable:
                trans, rot = float("inf"), float("inf")
            out[name] = (trans, rot)
            held &= trans < cfg.strict_translation and rot < cfg.strict_rotation_deg
            d.xfrc_applied[body] = 0.0
    finally:
        d.xfrc_applied[body] = 0.0
        restore_state(run, state)
    return bool(held), out


def save_state(d):
    """Everything a restore needs of an ``MjData`` (positions, velocities, actuation, mocap, equalities, time)."""
    return (
        d.qpos.copy(),
        d.qvel.copy(),
        d.act.copy(),
        d.ctrl.copy(),
        d.mocap_pos.copy(),
        d.mocap_quat.copy(),
        d.eq_active.copy(),
        d.time,
    )


def restore_state(run: TrialRun, state) -> None:
    """Put ``run.data`` back at a :func:`save_state` state (and recompute the derived quantities)."""
    d = run.data
    d.qpos[:], d.qvel[:], d.act[:], d.ctrl[:], d.mocap_pos[:], d.mocap_quat[:], d.eq_active[:], d.time = state
    d.qacc_warmstart[:] = 0.0
    run.mj.mj_forward(run.model, d)
