"""Arm execution: the whole robot, its joints driven by its position servos, runs the plan as given.

- reach: the fingers go to the plan's pre-shape at home (:meth:`TrialRun.preshape_hand`), then the arm
  follows ``plan.path`` joint segment by joint segment (smoothstep, ``reach_speed`` at most) to
  ``plan.theta_pregrasp`` and settles. Nothing is re-solved. Any contact of a robot geom (arm, palm or
  finger) with anything else on the way is the plan's own collision: ``approach_collision``.
- approach: the hand frame moves along the straight Cartesian line from the pre-grasp pose (forward
  kinematics of ``plan.theta_pregrasp``) to ``plan.transform_hand_to_world`` in ``approach_s``, tracked by
  differential IK with mink (:class:`sim.diffik.ArmDiffIK`, every ``ik_tick_s``; joint limits and joint
  speed limits as mink limits; the posture task pulls towards ``plan.theta``'s arm joints). It is a guarded
  move: it stops, holding the arm where it is, as soon as the robot's contacts press harder than
  ``guard_force`` in total, fingers included. An arm (non-hand) link touching anything on the approach is
  ``approach_collision``; the hand touching the object is not a failure.
- lift: the hand frame rises ``lift_height`` along a vertical line in ``lift_s``, tracked the same way.
"""

from __future__ import annotations

import numpy as np

from sim.diffik import ArmDiffIK, PoseLine
from sim.errors import SimError
from sim.trial import ApproachEnd, EarlyEnd, Executor, TrialRun, smoothstep

__all__ = ["ArmExecutor"]

START_TOLERANCE = 1e-3  # rad (m): plan.path[0] must be the robot's start (home) to this


class ArmExecutor(Executor):
    """``approach_trace``: the hand frame's measured positions (world, m) at every tick of the last approach."""

    mode = "arm"

    def __init__(self) -> None:
        self.ik: ArmDiffIK | None = None
        self.approach_trace: list[np.ndarray] = []

    def reach(self, run: TrialRun, plan) -> EarlyEnd | None:
        robot, cfg = run.robot, run.cfg
        n_arm = robot.n_arm
        start = run.arm_q()
        if np.abs(plan.path[0] - start).max() > START_TOLERANCE:
            raise SimError(
                "plan.path must start at the robot's start configuration (its home: every trial starts there); "
                f"path[0] is {np.abs(plan.path[0] - start).max():.3f} rad away. Plan from robot.theta_home."
            )
        lo, hi = robot.limits.lower, robot.limits.upper
        for name, q in (("theta", plan.theta), ("theta_pregrasp", plan.theta_pregrasp)):
            if not robot.limits.contains(q, tol=1e-6):
                return EarlyEnd("unreachable", f"plan.{name} leaves the joint limits")
        if np.any(plan.path < lo[:n_arm] - 1e-6) or np.any(plan.path > hi[:n_arm] + 1e-6):
            return EarlyEnd("unreachable", "a waypoint of plan.path leaves the joint limits")
        run.preshape_hand(plan.theta[n_arm:], watch="reach")
        run.capture()
        for q0, q1 in zip(plan.path[:-1], plan.path[1:], strict=True):
            span = float(np.abs(q1 - q0).max())
            n = max(1, int(max(0.2, span / cfg.reach_speed) / run.dt))
            for k in range(n):
                run.set_arm_ctrl(q0 + smoothstep((k + 1) / n) * (q1 - q0))
                run.step(1, watch="reach")
            if run.failing_contacts:
                return EarlyEnd("approach_collision", f"contacts while reaching: {run.failing_contacts[:3]}")
        run.step(int(cfg.settle_s / run.dt), watch="reach")
        if run.failing_contacts:
            return EarlyEnd("approach_collision", f"contacts at the pre-grasp: {run.failing_contacts[:3]}")
        return None

    def _ik(self, run: TrialRun) -> ArmDiffIK:
        if self.ik is None:
            self.ik = ArmDiffIK(run.robot, run.robot.transform_base_to_world, run.cfg.reach_speed)
        return self.ik

    def _tick(self, run: TrialRun) -> int:
        return max(1, int(round(run.cfg.ik_tick_s / run.dt)))

    def approach(self, run: TrialRun, plan) -> ApproachEnd | EarlyEnd:
        cfg, robot = run.cfg, run.robot
        n_arm = robot.n_arm
        ik = self._ik(run)
        ik.reset(plan.theta_pregrasp[:n_arm], q_posture=plan.theta[:n_arm])
        T_goal = plan.transform_hand_to_world
        line = PoseLine(robot.hand_pose(plan.theta_pregrasp), T_goal)
        tick = self._tick(run)
        h = tick * run.dt
        n = max(1, int(np.ceil(cfg.approach_s / h)))
        fraction, stopped = 1.0, False
        self.approach_trace = [run.hand_pose()[:3, 3]]
        for k in range(n + 20):  # the line, then up to 20 ticks for the reference to converge at its end
            s = smoothstep(min(1.0, (k + 1) / n))
            if k >= n and _pose_close(ik.hand_pose(), T_goal):
                break
            run.set_arm_ctrl(ik.step(line.at(s), h))
            stop = self._guarded_steps(run, tick)
            self.approach_trace.append(run.hand_pose()[:3, 3])
            if stop:
                fraction, stopped = s, True
                break
            if run.failing_contacts:
                return EarlyEnd("approach_collision", f"arm contacts while approaching: {run.failing_contacts[:3]}")
        if not stopped and self._guarded_steps(run, int(cfg.approach_settle_s / run.dt)):
            stopped = True
        elif stopped:
            run.step(int(cfg.approach_settle_s / run.dt), watch="approach")
        if run.failing_contacts:
            return EarlyEnd("approach_collision", f"arm contacts while approaching: {run.failing_contacts[:3]}")
        return ApproachEnd(fraction, stopped)

    def _guarded_steps(self, run: TrialRun, n: int) -> bool:
        """Step ``n`` times watching the guard; when it trips, hold the arm where it is and return True."""
        for _ in range(n):
            run.step(1, watch="approach")
            if run.guard_tripped():
                run.set_arm_ctrl(run.arm_q())
                return True
        return False

    def lift(self, run: TrialRun) -> float:
        cfg, d = run.cfg, run.data
        ik = self._ik(run)
        ik.reset(run.arm_ctrl())
        T0 = ik.hand_pose()
        T1 = T0.copy()
        T1[2, 3] += cfg.lift_height
        line = PoseLine(T0, T1)
        tick = self._tick(run)
        n = max(1, int(np.ceil(cfg.lift_s / (tick * run.dt))))
        max_rise = 0.0
        for k in range(n):
            run.set_arm_ctrl(ik.step(line.at(smoothstep((k + 1) / n)), tick * run.dt))
            for _ in range(tick):
                run.step(1)
                max_rise = max(max_rise, float(d.xpos[run.target_body][2] - run.z0))
        return max_rise


def _pose_close(T_a: np.ndarray, T_b: np.ndarray, position: float = 1e-4, rotation: float = 1e-3) -> bool:
    """Within ``position`` m and ``rotation`` rad."""
    cos = np.clip((np.trace(T_a[:3, :3].T @ T_b[:3, :3]) - 1) / 2, -1.0, 1.0)
    return bool(np.linalg.norm(T_a[:3, 3] - T_b[:3, 3]) < position and np.arccos(cos) < rotation)
