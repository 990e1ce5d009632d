"""Finger drives like the real ones: how the harness closes a hand.

The real drives this stands in for (figures and sources in each robot's README, "Finger drives"):

- The BarrettHand BH8-280 closes each finger with one motor through worm gears: **not backdrivable** (a
  finger that stopped holds its position whatever the object pushes), **about 1 s from fully open to fully
  closed**, and its **TorqueSwitch**: when the proximal link meets enough resistance (its torque passes a
  breakaway threshold) it stops and holds, and the motor goes on curling the distal link alone until that
  one stalls too or reaches its limit.
- A gripper without a breakaway (katana_gripper, the Katana 6M180's angle gripper: two pivoting fingers on one
  motor): the fingers close at the drive's speed and stop where the motor's torque reaches its limit, then
  hold.

Model (MuJoCo): every closing hand dof's first joint has a stiff position servo (the dof's ``actuator``, a
high force limit: a stalled finger is not pushed back); this module ramps its target from where the finger
is towards the dof's ``closed`` value (or on to the actuator's ctrlrange where that reaches further, so that
a finger blocked by a thin object just short of its limit still stretches its servo to the stall) at
``drive.closing_speed`` and **freezes the target** once the
servo's force passes ``drive.primary_stall``, so the active force never much exceeds the threshold and
every finger presses with about the same torque (balanced fingers: finger 3 is not pushed back by fingers 1
and 2). A coupled joint (the distal link) follows its joint equality while the driven joint moves; at the
breakaway this module switches that equality off and ramps the coupled joint's own servo (an actuator on a
fixed tendon whose length is the coupling residual, ``ctrl`` = the extra bend beyond the coupling) at
``drive.coupled_speed`` until its force passes ``drive.coupled_stall`` or the joint reaches its limit.
After :meth:`HandDrive.close` returns, the frozen targets keep the grip (the servos hold): the metadata's
``drive.hold`` "position" (the default). With ``drive.hold`` "torque" (a motor commanded to its closed position
under a torque limit, which presses on when its object slips away) the caller calls :meth:`HandDrive.hold` before
every later step: it sets each driven joint's servo target where the servo pushes with that closing's stall at the
finger's present position, so the finger keeps pressing with the stall wherever the object lets it go.

The stall (``primary_stall``) is the hand metadata's unless overridden: per closing by
``DriveConfig.primary_stall`` (the driven joint's units), or for every closing of a :class:`HandDrive` by
:meth:`HandDrive.set_stall_force` (a grip force in N, turned into a stall by the metadata's
``drive.grip_lever``). Where no figure is published (the Katana's grip force) a judge can so run the same
trials at several forces. An override the servo cannot reach (above its actuator's force limit) is refused.

Everything changed is in ``MjData`` (``ctrl``, ``eq_active``), never in the model, so a model can be reused
across trials. The drive's figures come from the hand metadata's ``drive`` section (``docs/robots.md``).
Units: rad, m, s, N m (revolute) or N (prismatic).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sim.errors import SimError

__all__ = ["CloseReport", "DriveConfig", "FingerClose", "HandDrive"]


@dataclass(frozen=True)
class DriveConfig:
    """Timing of one closing. ``max_s``: stop waiting after this long (fingers still moving are reported as
    ``timeout``); ``settle_s``: after every finger stopped, keep stepping this long (contacts settle)."""

    max_s: float = 3.0  # [s] > 1 s of flexion + 1 s of distal curl of the BarrettHand
    settle_s: float = 0.15  # [s]
    limit_tolerance: float = 1e-3  # [rad or m] a joint this close to its limit has reached it
    spin_up_s: float = 0.1  # [s] the commanded speed rises linearly to the drive's speed (motor spin-up)
    primary_stall: float | None = None  # [N m or N] this closing's stall; None: the drive's (hand.json or set)


@dataclass
class FingerClose:
    """How one closing dof stopped.

    ``primary_stop``: ``"contact"`` (its servo force passed ``primary_stall``: the breakaway),
    ``"limit"`` (it reached its ``closed`` value) or ``"timeout"``. The commanded speed spins up over
    ``DriveConfig.spin_up_s``, so the force that accelerates a finger at the start stays below the threshold.
    ``coupled_stop``: for a dof with a breakaway, how its coupled joints stopped (``"stall"``, ``"limit"``,
    ``"timeout"``), else ``None``.
    ``pushed_back``: the largest backward motion of the driven joint from its furthest closed position during
    closing (rad or m; a backdriven finger shows here).
    """

    dof: str
    primary_stop: str = "timeout"
    primary_position: float = 0.0
    primary_force: float = 0.0
    coupled_stop: str | None = None
    coupled_force: float | None = None
    pushed_back: float = 0.0
    stop_time: float | None = None  # [s] from the start of closing until the driven joint stopped


@dataclass
class CloseReport:
    """One closing: its duration (s), the peak speed of any closing joint (rad/s or m/s) and each finger."""

    duration_s: float
    peak_speed: float
    fingers: list[FingerClose] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "duration_s": self.duration_s,
            "peak_speed": self.peak_speed,
            "fingers": [f.__dict__.copy() for f in self.fingers],
        }


@dataclass
class _Coupled:
    joint: str
    qpos: int
    dof: int
    upper: float
    equalities: list[int]
    actuator: int  # the residual servo
    ctrl_max: float


@dataclass
class _Finger:
    name: str
    actuator: int
    qpos: int
    dof: int
    closed: float
    coupled: list[_Coupled]
    target_max: float  # the servo target's end: ``closed``, or the actuator's ctrlrange beyond it


class HandDrive:
    """The closing drives of ``robot``'s hand in a compiled MuJoCo ``model`` (a robot file, a scene in arm
    or floating mode). Raises :class:`SimError` naming what is missing (the metadata's ``drive`` section, a
    coupled joint's residual servo). :attr:`primary_stall` is the stall every closing uses (the metadata's
    ``drive.primary_stall`` until :meth:`set_stall_force` or :meth:`set_primary_stall` changes it)."""

    def __init__(self, model, robot):
        import mujoco

        meta = robot.metadata
        if meta.drive is None:
            raise SimError(f"{robot.name}: hand.json has no 'drive' section (the finger drives' speed and torques)")
        self.drive = meta.drive
        self.primary_stall = float(meta.drive.primary_stall)
        self.last_stall: float | None = None  # the stall of the last :meth:`close` (what :meth:`hold` keeps)
        self._robot_name = robot.name
        self.model = model
        self._mj = mujoco
        self.fingers: list[_Finger] = []
        for dof in meta.hand_dofs:
            if not dof.closing:
                continue
            primary, *others = list(dof.joints)
            jp = model.joint(primary)
            coupled = []
            for j in others if self.drive.coupled_speed is not None else []:
                jc = model.joint(j)
                pair = {jc.id, jp.id}
                eqs = [
                    k
                    for k in range(model.neq)
                    if model.eq_type[k] == mujoco.mjtEq.mjEQ_JOINT and {model.eq_obj1id[k], model.eq_obj2id[k]} == pair
                ]
                act = self._residual_actuator(jc.id)
                if act is None:
                    raise SimError(
                        f"{robot.model_path.name}: joint {j!r} of hand dof {dof.name!r} has no servo on a fixed tendon "
                        f"holding it (needed for the drive's coupled_speed/coupled_stall breakaway)"
                    )
                coupled.append(
                    _Coupled(
                        j,
                        int(jc.qposadr[0]),
                        int(jc.dofadr[0]),
                        float(jc.range[1]),
                        eqs,
                        act,
                        float(model.actuator_ctrlrange[act][1]),
                    )
                )
            self.fingers.append(
                _Finger(
                    dof.name,
                    model.actuator(dof.actuator).id,
                    int(jp.qposadr[0]),
                    int(jp.dofadr[0]),
                    float(dof.closed),
                    coupled,
                    self._target_max(model.actuator(dof.actuator).id, float(dof.closed)),
                )
            )

    def _target_max(self, a: int, closed: float) -> float:
        """Where the ramp of servo ``a``'s target ends: at the dof's ``closed`` value, or further where the
        actuator's ctrlrange reaches beyond it (a finger blocked just short of its closed limit by a thin object
        then still stretches its servo up to the stall)."""
        m = self.model
        return max(closed, float(m.actuator_ctrlrange[a][1])) if m.actuator_ctrllimited[a] else closed

    def _stall_limit(self) -> float:
        """The largest stall every closing dof's servo can reach: the least actuator force limit (inf when none
        is force-limited)."""
        m = self.model
        limits = [
            float(min(abs(m.actuator_forcerange[f.actuator][0]), abs(m.actuator_forcerange[f.actuator][1])))
            for f in self.fingers
            if m.actuator_forcelimited[f.actuator]
        ]
        return min(limits, default=float("inf"))

    def _checked_stall(self, value, what: str) -> float:
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise SimError(f"{self._robot_name}: {what} must be a positive number; got {value!r}") from None
        if not np.isfinite(value) or value <= 0:
            raise SimError(f"{self._robot_name}: {what} must be a positive finite number; got {value!r}")
        limit = self._stall_limit()
        if value >= limit:
            raise SimError(
                f"{self._robot_name}: {what} {value:g} is not below the finger servos' force limit {limit:g} "
                f"(the actuators' forcerange): the drive could never stop on it"
            )
        return value

    def set_primary_stall(self, value: float) -> None:
        """Stall of every later closing, in the driven joint's units (N m or N), instead of the metadata's."""
        self.primary_stall = self._checked_stall(value, "primary_stall")

    def set_stall_force(self, grip_force: float) -> None:
        """Stall of every later closing from a grip force in N (the force each finger presses on the object):
        ``grip_force`` x the metadata's ``drive.grip_lever``. Raises :class:`SimError` for a hand whose
        metadata states no ``grip_lever``, or a force the servos cannot reach."""
        lever = self.drive.grip_lever
        if lever is None:
            raise SimError(
                f"{self._robot_name}: hand.json's drive states no 'grip_lever' (the stall per newton of grip "
                f"force), so a grip force of {grip_force!r} N cannot be turned into a stall; set the stall itself "
                f"(HandDrive.set_primary_stall or DriveConfig.primary_stall)"
            )
        try:
            force = float(grip_force)
        except (TypeError, ValueError):
            raise SimError(f"{self._robot_name}: grip force must be a positive number; got {grip_force!r}") from None
        self.primary_stall = self._checked_stall(force * lever, f"grip force {force:g} N x grip_lever {lever:g} =")

    def _residual_actuator(self, joint_id: int) -> int | None:
        m, mj = self.model, self._mj
        for a in range(m.nu):
            if m.actuator_trntype[a] != mj.mjtTrn.mjTRN_TENDON:
                continue
            t = m.actuator_trnid[a][0]
            adr, num = m.tendon_adr[t], m.tendon_num[t]
            wraps = range(adr, adr + num)
            if any(m.wrap_type[w] == mj.mjtWrap.mjWRAP_JOINT and m.wrap_objid[w] == joint_id for w in wraps):
                return a
        return None

    def _hold_ctrl(self, data, a: int) -> float:
        """The ctrl at which servo ``a`` pushes with zero force at its present length (gain*ctrl + bias = 0)."""
        m = self.model
        g, b = m.actuator_gainprm[a][0], m.actuator_biasprm[a]
        return float(-(b[0] + b[1] * data.actuator_length[a]) / g)

    def hold(self, data) -> None:
        """After :meth:`close`, a torque hold's control for the next step: each driven joint's servo target set where
        the servo pushes with the last closing's stall at the joint's present position (``drive.hold`` "torque"; the
        caller calls it before every step). Raises :class:`SimError` before any closing."""
        if self.last_stall is None:
            raise SimError("HandDrive.hold: close the hand first (hold keeps the last closing's stall)")
        gains = self.model.actuator_gainprm
        for f in self.fingers:
            data.ctrl[f.actuator] = self._hold_ctrl(data, f.actuator) + self.last_stall / float(gains[f.actuator][0])

    def close(self, data, step: Callable[[int], None] | None = None, config: DriveConfig | None = None) -> CloseReport:
        """Close every closing dof from where it is; return how each stopped. ``step(n)`` advances the
        simulation n steps (default ``mujoco.mj_step``; the harness passes its own, with its checks)."""
        cfg = config or DriveConfig()
        m, drv = self.model, self.drive
        stall = (
            self.primary_stall
            if cfg.primary_stall is None
            else self._checked_stall(cfg.primary_stall, "DriveConfig.primary_stall")
        )
        self.last_stall = stall
        if step is None:

            def step(n: int) -> None:
                for _ in range(n):
                    self._mj.mj_step(m, data)

        dt = float(m.opt.timestep)
        self._mj.mj_forward(m, data)
        reports = [FingerClose(f.name) for f in self.fingers]
        target = [float(data.qpos[f.qpos]) for f in self.fingers]
        best = list(target)
        phase = ["closing"] * len(self.fingers)  # -> "coupled" (breakaway) -> "done"
        coupled_target: list[list[float]] = [[] for _ in self.fingers]
        dofs = [f.dof for f in self.fingers] + [c.dof for f in self.fingers for c in f.coupled]
        peak = 0.0
        t, settle = 0.0, 0.0
        while t < cfg.max_s and settle < cfg.settle_s:
            speed = min(1.0, (t + dt) / cfg.spin_up_s) if cfg.spin_up_s > 0 else 1.0  # fraction of full speed
            for i, f in enumerate(self.fingers):
                r = reports[i]
                if phase[i] == "closing":
                    force = float(data.actuator_force[f.actuator])
                    reached = data.qpos[f.qpos] >= f.closed - cfg.limit_tolerance
                    if force > stall or reached:
                        r.primary_stop = "contact" if force > stall else "limit"
                        r.stop_time = t
                        if f.coupled and r.primary_stop == "contact":
                            phase[i] = "coupled"
                            for c in f.coupled:  # the TorqueSwitch: the distal link goes on alone
                                for e in c.equalities:
                                    data.eq_active[e] = 0
                                coupled_target[i].append(self._hold_ctrl(data, c.actuator))
                        else:
                            phase[i] = "done"
                    else:
                        target[i] = min(target[i] + speed * drv.closing_speed * dt, f.target_max)
                        data.ctrl[f.actuator] = target[i]
                elif phase[i] == "coupled":
                    stops = []
                    for k, c in enumerate(f.coupled):
                        force = float(data.actuator_force[c.actuator])
                        if force > drv.coupled_stall:
                            stops.append("stall")
                        elif data.qpos[c.qpos] >= c.upper - cfg.limit_tolerance or coupled_target[i][k] >= c.ctrl_max:
                            stops.append("limit")
                        else:
                            coupled_target[i][k] = min(coupled_target[i][k] + drv.coupled_speed * dt, c.ctrl_max)
                            data.ctrl[c.actuator] = coupled_target[i][k]
                            stops.append("")
                    if all(stops):
                        r.coupled_stop = stops[0] if len(set(stops)) == 1 else ",".join(stops)
                        r.coupled_force = float(max(data.actuator_force[c.actuator] for c in f.coupled))
                        phase[i] = "done"
            step(1)
            t += dt
            peak = max(peak, float(np.abs(data.qvel[dofs]).max(initial=0.0)))
            for i, f in enumerate(self.fingers):
                q = float(data.qpos[f.qpos])
                best[i] = max(best[i], q)
                reports[i].pushed_back = max(reports[i].pushed_back, best[i] - q)
            if all(p == "done" for p in phase):
                settle += dt
        for i, f in enumerate(self.fingers):
            reports[i].primary_position = float(data.qpos[f.qpos])
            reports[i].primary_force = float(data.actuator_force[f.actuator])
            if phase[i] == "coupled":
                reports[i].coupled_stop = "timeout"
                reports[i].coupled_force = float(max(data.actuator_force[c.actuator] for c in f.coupled))
        return CloseReport(t, peak, reports)
