"""``rrt_connect``: the straight joint segment where it is valid, else OMPL's RRTConnect in arm joint space
(the joint limits as bounds) followed by OMPL's path simplification (vertex reduction, then shortcuts).

Each state is checked by :class:`~grasp_opt.approach.family.JointSpaceValidity` (coal, through Pinocchio) and
each motion by OMPL's discrete motion validator at the problem's ``resolution_rad`` (its L2 joint step, set as
OMPL's state-validity-checking resolution, a fraction of the space's maximum extent). Planning stops after the
problem's ``max_checks`` state checks (a count: the status ``no_path``), or past ``safety_time_s`` (the status
``safety_time_limit``, a guard against a hung query, never reached by a normal one). Deterministic with the
problem's ``seed``: OMPL's seed generator is reset (``ompl.util.RNG.setSeed``) before the planner and the
simplifier make their generators, and the simplification runs a fixed number of steps, not a time budget.
(OMPL logs an error when the seed is reset after its first use in the process; the reseed still takes effect
for the generators made afterwards, and the message is silenced here.)
"""

from __future__ import annotations

import time

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from grasp_opt.approach.family import (
    ApproachDiagnostics,
    ApproachOutcome,
    ApproachPlanner,
    ApproachProblem,
    path_length,
)
from grasp_opt.approach.straight import StraightLine

__all__ = ["RRTConnect"]


def _quiet_seed(seed: int) -> None:
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL refuses 0
    finally:
        ou.setLogLevel(level)


class RRTConnect(ApproachPlanner):
    name = "rrt_connect"
    summary = "the straight segment where valid, else OMPL RRTConnect + path simplification in arm joint space"

    #: simplification steps (OMPL's ``maxSteps`` of vertex reduction and of partial shortcutting; 0: OMPL's
    #: default, one per vertex)
    simplify_steps: int = 0

    def solve(self, problem: ApproachProblem) -> ApproachOutcome:
        t0 = time.perf_counter()
        v = problem.validity
        checks0 = v.n_checks
        outcome, blocked = StraightLine.run(problem, self.name, t0)
        if outcome is not None:
            return outcome

        n = problem.n
        _quiet_seed(problem.seed)
        space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i in range(n):
            bounds.setLow(i, float(problem.lower[i]))
            bounds.setHigh(i, float(problem.upper[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(lambda s: v([s[i] for i in range(n)]))
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(problem.resolution_rad / space.getMaximumExtent())
        ss.setPlanner(og.RRTConnect(si))
        start, goal = space.allocState(), space.allocState()
        for i in range(n):
            start[i], goal[i] = float(problem.start[i]), float(problem.goal[i])
        ss.setStartAndGoalStates(start, goal)
        budget = int(problem.max_checks)
        deadline = t0 + problem.safety_time_s
        timed_out = [False]

        def spent() -> bool:
            if time.perf_counter() > deadline:
                timed_out[0] = True
                return True
            return v.n_checks - checks0 >= budget

        level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_ERROR)  # OMPL's info lines ("created N states") on every query
        condition = ob.PlannerTerminationCondition(spent)
        try:
            status = ss.solve(condition)
            exact = status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION
            if exact:
                path = ss.getSolutionPath()
                simplifier = og.PathSimplifier(si)
                simplifier.reduceVertices(path, self.simplify_steps)
                simplifier.partialShortcutPath(path, self.simplify_steps)
                simplifier.reduceVertices(path, self.simplify_steps)
        finally:
            ou.setLogLevel(level)
            del condition
        elapsed = time.perf_counter() - t0
        if not exact:
            checks = v.n_checks - checks0
            why = f"past the safety limit of {problem.safety_time_s:g} s" if timed_out[0] else f"budget {budget} checks"
            detail = f"RRTConnect: {status.asString()} after {checks} state checks ({why})"
            status_name = "safety_time_limit" if timed_out[0] else "no_path"
            d = ApproachDiagnostics(self.name, "", status_name, elapsed, float("nan"), blocked, 0, checks, detail)
            return ApproachOutcome(None, d)
        Q = np.array([[path.getState(k)[i] for i in range(n)] for k in range(path.getStateCount())])
        Q[0], Q[-1] = problem.start, problem.goal  # exactly (OMPL copies them; this removes float noise)
        d = ApproachDiagnostics(
            self.name, self.name, "ok", elapsed, path_length(Q), blocked, len(Q), v.n_checks - checks0
        )
        return ApproachOutcome(Q, d)
