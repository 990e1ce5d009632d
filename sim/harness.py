"""The grasp-and-lift harness (docs/harness.md): executes a :class:`grasp_opt.GraspPlan` in MuJoCo and
judges the lift.

The harness executes the plan as given and never re-solves it: no IK for the pre-grasp, no other path.
Sequence: reach the pre-grasp (``arm`` mode: the fingers take the plan's pre-shape at home, then the arm
follows ``plan.path`` to ``plan.theta_pregrasp``; ``floating`` mode: the hand alone is placed at the hand
pose of ``plan.theta_pregrasp``), the straight approach of the hand frame to ``plan.transform_hand_to_world``
(arm mode: a Cartesian line tracked by differential IK with mink), a guarded move that stops where the
robot's contacts press harder than ``guard_force`` in total, fingers included; close with the robot's finger
drives (:meth:`sim.trial.TrialRun.close_hand`, :mod:`sim.finger_drive`); lift 10 cm in 1 s; hold 2 s.
Nothing holds the object but friction and the fingers. The executors are :mod:`sim.execute_arm` and
:mod:`sim.execute_floating`; the trial state, the stepping and the judge are :mod:`sim.trial`.

Success: the object ends at least 5 cm above where it started and still touches the hand. Strict success
adds a slip below 5 cm and 15 degrees relative to the hand frame from the end of closing to the end of the
hold (the DexGraspBench thresholds). Failure reasons (:data:`sim.trial.FAILURE_REASONS`, each defined in
:mod:`sim.trial`): ``unreachable`` (the plan leaves the joint limits), ``approach_collision`` (the plan
itself collides: any robot contact on the reach, an arm link's on the approach), ``pushed_away`` (the target
moved more than 2 cm before the fingers closed, or fell below the table top, and was not lifted),
``not_lifted``, ``dropped``, ``slipped``, ``sim_unstable``. Divergence is never an exception. The outcome
also reports the hand's pose error at the end of the approach (both modes) and the executed grasp's family at
the end of closing (:mod:`sim.grasp_family`, from the hand pose, the contacts and the target's true surface).

A scripted grasp (a theta without a plan) becomes a plan with :func:`sim.scripted.plan_from_theta`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from grasp_opt import GraspPlan, GraspResult
from sim.errors import SimError
from sim.execute_arm import ArmExecutor
from sim.execute_floating import FloatingExecutor
from sim.grasp_family import executed_family
from sim.scene import Scene
from sim.trial import (
    FAILURE_REASONS,
    TABLE_TOP_Z,
    ContactRecord,
    EarlyEnd,
    Executor,
    SimUnstable,
    TrialConfig,
    TrialOutcome,
    TrialRun,
    disturb,
    judge,
    pose_error,
    restore_state,
    save_state,
    slip,
)

__all__ = [
    "EXECUTORS",
    "FAILURE_REASONS",
    "ContactRecord",
    "DisturbanceOutcome",
    "TrialConfig",
    "TrialOutcome",
    "run_disturbance_trial",
    "run_trial",
]

EXECUTORS: dict[str, type[Executor]] = {"arm": ArmExecutor, "floating": FloatingExecutor}
PLAN_POSITION_TOLERANCE = 1e-3  # m: plan.transform_hand_to_world must be the hand pose of plan.theta to this
PLAN_ROTATION_TOLERANCE_DEG = 0.1


@dataclass
class DisturbanceOutcome:
    """DexGraspBench-like test: after closing and lifting, gravity off, the object's weight applied along
    each of +-x, +-y, +-z for 2 s; success when every direction keeps the slip under the strict thresholds."""

    success: bool
    per_direction: dict[str, tuple[float, float]]  # name -> (translation m, rotation deg)
    base: TrialOutcome


def check_plan(plan, robot) -> GraspPlan:
    """``plan`` if it is a :class:`GraspPlan` this robot can execute as given, else a :class:`SimError`
    saying what to pass."""
    if isinstance(plan, GraspResult):
        raise SimError(
            "run_trial takes the plan, not the planner's result: pass result.plan (None when result.ok is False)"
        )
    if plan is None:
        raise SimError("no plan to execute (a planner result with status 'no_grasp' has plan None: check result.ok)")
    if not isinstance(plan, GraspPlan):
        raise SimError(
            f"run_trial needs a grasp_opt.GraspPlan, got {type(plan).__name__}: pass GraspResult.plan from the "
            "planner, or sim.scripted.plan_from_theta(robot, theta) for a scripted theta"
        )
    if plan.theta.shape != (robot.dof,):
        raise SimError(f"plan.theta has {plan.theta.shape[0]} values; robot {robot.name!r} has theta in R^{robot.dof}")
    if plan.n_arm != robot.n_arm:
        raise SimError(
            f"plan.path has {plan.n_arm} joints per waypoint; robot {robot.name!r} has {robot.n_arm} arm joints"
        )
    dp, dr = pose_error(robot.hand_pose(plan.theta), plan.transform_hand_to_world)
    if dp > PLAN_POSITION_TOLERANCE or dr > PLAN_ROTATION_TOLERANCE_DEG:
        raise SimError(
            f"plan.transform_hand_to_world is not the hand pose of plan.theta for {robot.name!r} at this scene's "
            f"base ({dp * 1e3:.1f} mm, {dr:.2f} deg off): the plan was made for another robot or base"
        )
    return plan


def run_trial(
    scene: Scene,
    plan: GraspPlan,
    mode: str = "arm",
    config: TrialConfig | None = None,
    strip_path=None,
) -> TrialOutcome:
    """Execute ``plan`` in ``scene`` with the whole robot (``mode="arm"``) or the hand alone (``"floating"``).

    ``plan``: a :class:`grasp_opt.GraspPlan` (``GraspResult.plan``, or :func:`sim.scripted.plan_from_theta`).
    ``strip_path``: write a PNG strip of five moments of the trial (pre-grasp, end of approach, closed,
    lifted, held).
    """
    cfg = (config or TrialConfig()).validate()
    if mode not in EXECUTORS:
        raise SimError(f"mode must be one of {sorted(EXECUTORS)}; got {mode!r}")
    plan = check_plan(plan, scene.robot)
    frames: list | None = [] if strip_path is not None else None
    t_wall = time.perf_counter()
    run = TrialRun(scene, mode, cfg, frames)
    outcome = _execute(run, EXECUTORS[mode](), plan)
    outcome.wall_time = time.perf_counter() - t_wall
    if frames:
        from sim.render import save_png

        save_png(np.concatenate(frames, axis=1), strip_path)
    return outcome


def _execute(run: TrialRun, executor: Executor, plan: GraspPlan) -> TrialOutcome:
    """The shared sequence: reach, approach, close, lift, hold, judge."""
    d, cfg = run.data, run.cfg
    approach = None
    pose_err = (float("nan"), float("nan"))
    displacement = float("nan")
    family = ""
    try:
        end = executor.reach(run, plan)
        if end is None:
            end = executor.approach(run, plan)
        if not isinstance(end, EarlyEnd):
            approach = end
            pose_err = pose_error(plan.transform_hand_to_world, run.hand_pose())
            displacement = run.object_displacement()
            run.capture()
            if d.xpos[run.target_body][2] < TABLE_TOP_Z:
                end = EarlyEnd("pushed_away", "the target fell below the table top before closing")
        if isinstance(end, EarlyEnd):
            outcome = TrialOutcome(False, False, end.reason, 0.0, 0.0, 0.0, mode=run.mode, detail=end.detail)
        else:
            pushed = displacement > cfg.pushed_distance
            run.close_hand()
            run.capture()
            contacts = run.hand_object_contacts()
            family = executed_family(run, contacts)
            T_close = run.object_in_hand()
            max_rise = executor.lift(run)
            run.capture()
            penetration = []
            for _ in range(int(cfg.hold_s / run.dt) // 25):
                run.step(25)
                max_rise = max(max_rise, float(d.xpos[run.target_body][2] - run.z0))
                penetration.append(run.hand_object_penetration())
            run.capture()
            outcome = judge(run, T_close, max_rise, pushed)
            outcome.contacts = contacts
            outcome.hold_penetration = float(np.median(penetration)) if penetration else float("nan")
            if outcome.success and cfg.disturb:
                outcome.robust_success, outcome.disturbance = disturb(run)
            if outcome.failure_reason == "pushed_away":
                outcome.detail = (
                    f"the target moved {displacement * 100:.1f} cm before closing"
                    if pushed
                    else "the target was pushed off the table while the fingers closed"
                )
    except SimUnstable as exc:
        outcome = TrialOutcome(False, False, "sim_unstable", 0.0, 0.0, 0.0, mode=run.mode, detail=str(exc))
    outcome.arm_contacts = list(run.failing_contacts)
    outcome.grasp_family = family
    outcome.hand_position_error, outcome.hand_rotation_error_deg = pose_err
    outcome.object_displacement_before_close = displacement
    if approach is not None:
        outcome.approach_fraction, outcome.guard_stopped = approach.fraction, approach.guard_stopped
    outcome.sim_time = run.steps * run.dt
    return outcome


def run_disturbance_trial(scene: Scene, plan: GraspPlan, config: TrialConfig | None = None) -> DisturbanceOutcome:
    """Floating-hand disturbance protocol, gravity off (see :class:`DisturbanceOutcome`); the tables' robust
    success is :func:`run_trial`'s (``TrialOutcome.robust_success``, in the trial's own mode)."""
    cfg = replace(config or TrialConfig(), disturb=False).validate()
    plan = check_plan(plan, scene.robot)
    run = TrialRun(scene, "floating", cfg, None)
    base = _execute(run, FloatingExecutor(), plan)
    if not base.success:
        return DisturbanceOutcome(False, {}, base)
    m, d = run.model, run.data
    state = save_state(d)
    weight = float(m.body_subtreemass[run.target_body]) * 9.81
    results = {}
    saved_gravity = m.opt.gravity.copy()
    try:
        m.opt.gravity[:] = 0.0
        for name, axis in (("+x", 0), ("-x", 0), ("+y", 1), ("-y", 1), ("+z", 2), ("-z", 2)):
            restore_state(run, state)
            T0 = run.object_in_hand()
            f = np.zeros(6)
            f[axis] = weight if name[0] == "+" else -weight
            d.xfrc_applied[run.target_body] = f
            try:
                run.step(int(cfg.disturbance_s / m.opt.timestep))
                results[name] = slip(T0, run.object_in_hand())
            except SimUnstable:
                results[name] = (float("inf"), float("inf"))
            d.xfrc_applied[run.target_body] = 0.0
    finally:
        m.opt.gravity[:] = saved_gravity
    ok = all(t < cfg.strict_translation and r < cfg.strict_rotation_deg for t, r in results.values())
    return DisturbanceOutcome(ok, results, base)
