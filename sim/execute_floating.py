"""Floating-hand execution: the hand alone (a free body welded to a mocap target) runs the plan's approach.

- reach: the hand is placed at the plan's pre-grasp (the hand pose of ``plan.theta_pregrasp``, by forward
  kinematics; nothing is re-solved), fingers at the plan's pre-shape, and settles; a contact of the hand
  with anything there means the plan's pre-grasp collides (``approach_collision``);
- approach: the mocap target moves the hand root along the straight line to ``plan.transform_hand_to_world``
  in ``approach_s`` (smoothstep), stopping where the guard trips; then a settle;
- lift: the mocap target rises ``lift_height`` in ``lift_s``.
"""

from __future__ import annotations

import numpy as np

from sim.diffik import PoseLine
from sim.mjcf import FLOATING_MOCAP
from sim.mujoco_state import mat_to_quat, quat_to_mat
from sim.trial import ApproachEnd, EarlyEnd, Executor, TrialRun, smoothstep

__all__ = ["FloatingExecutor"]


class FloatingExecutor(Executor):
    mode = "floating"

    def reach(self, run: TrialRun, plan) -> EarlyEnd | None:
        robot = run.robot
        # the hand root rides rigidly with the hand frame: its pose in the hand frame, from any theta
        self.transform_root_to_hand = np.linalg.inv(robot.hand_pose(plan.theta)) @ robot.frame_pose(
            plan.theta, robot.metadata.hand_root_body
        )
        self.mocap = run.model.body(FLOATING_MOCAP).mocapid[0]
        hand = plan.theta[robot.n_arm :]
        self._set_mocap(run, robot.hand_pose(plan.theta_pregrasp) @ self.transform_root_to_hand, teleport=True)
        run.set_hand_ctrl(hand)
        run.set_hand_qpos(hand)
        run.mj.mj_forward(run.model, run.data)
        run.capture()
        run.step(int(run.cfg.settle_s / run.dt), watch="reach")
        if run.failing_contacts:
            return EarlyEnd("approach_collision", f"the hand at the pre-grasp touches: {run.failing_contacts[:3]}")
        return None

    def approach(self, run: TrialRun, plan) -> ApproachEnd:
        cfg = run.cfg
        line = PoseLine(self._get_mocap(run), plan.transform_hand_to_world @ self.transform_root_to_hand)
        n = max(1, int(round(cfg.approach_s / run.dt)))
        fraction, stopped = 1.0, False
        for k in range(n):
            s = smoothstep((k + 1) / n)
            self._set_mocap(run, line.at(s))
            run.step(1, watch="approach")
            if run.guard_tripped():
                self._set_mocap(run, run.body_pose(run.hand_root_body))  # stop where the hand is
                fraction, stopped = (k + 1) / n, True
                break
        run.step(int(cfg.approach_settle_s / run.dt), watch="approach")
        return ApproachEnd(fraction, stopped)

    def lift(self, run: TrialRun) -> float:
        cfg, d = run.cfg, run.data
        T0 = self._get_mocap(run)
        n = max(1, int(cfg.lift_s / run.dt))
        max_rise = 0.0
        for k in range(n):
            T = T0.copy()
            T[2, 3] += cfg.lift_height * smoothstep((k + 1) / n)
            self._set_mocap(run, T)
            run.step(1)
            max_rise = max(max_rise, float(d.xpos[run.target_body][2] - run.z0))
        return max_rise

    # -------------------------------------------------------------- the mocap target
    def _set_mocap(self, run: TrialRun, T: np.ndarray, teleport: bool = False) -> None:
        """Move the mocap target to ``transform_root_to_world`` ``T``; with ``teleport`` also put the (welded)
        hand there, at rest."""
        q = mat_to_quat(T[:3, :3])
        run.data.mocap_pos[self.mocap] = T[:3, 3]
        run.data.mocap_quat[self.mocap] = q
        if teleport:
            j = run.model.joint(f"{FLOATING_MOCAP}/free")
            run.data.qpos[j.qposadr[0] : j.qposadr[0] + 7] = np.r_[T[:3, 3], q]
            run.data.qvel[j.dofadr[0] : j.dofadr[0] + 6] = 0.0

    def _get_mocap(self, run: TrialRun) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = quat_to_mat(run.data.mocap_quat[self.mocap])
        T[:3, 3] = run.data.mocap_pos[self.mocap]
        return T
