"""``straight``: the straight joint segment from the start to the goal, if every state on it (at the
problem's resolution) is valid; otherwise ``no_path``. The first thing every planner tries."""

from __future__ import annotations

import time

import numpy as np

from grasp_opt.approach.family import (
    ApproachDiagnostics,
    ApproachOutcome,
    ApproachPlanner,
    ApproachProblem,
    path_length,
)

__all__ = ["StraightLine", "check_endpoints"]


def check_endpoints(problem: ApproachProblem) -> tuple[str, str] | None:
    """``(status, detail)`` when the start or the goal is out of the joint limits or in collision, else None."""
    for name, q, status in (("start", problem.start, "invalid_start"), ("goal", problem.goal, "invalid_goal")):
        if np.any(q < problem.lower - 1e-9) or np.any(q > problem.upper + 1e-9):
            return status, f"the {name} is outside the joint limits"
        if not problem.validity(q):
            return status, f"the {name} is in collision ({problem.validity.why_invalid(q)})"
    return None


class StraightLine:
    """The straight-segment test shared by the planners (not registered itself: see :class:`Straight`)."""

    @staticmethod
    def run(problem: ApproachProblem, name: str, t0: float) -> tuple[ApproachOutcome | None, bool | None]:
        """``(outcome, blocked)``: an ``ok`` outcome (named ``name``, used ``straight``) when the segment is
        clear; a failed outcome when an endpoint is invalid; ``(None, True)`` when only the segment is
        blocked."""
        v = problem.validity
        checks0 = v.n_checks
        bad = check_endpoints(problem)
        if bad is not None:
            d = ApproachDiagnostics(
                name, "", bad[0], time.perf_counter() - t0, float("nan"), None, 0, v.n_checks - checks0, bad[1]
            )
            return ApproachOutcome(None, d), None
        length = float(np.linalg.norm(problem.goal - problem.start))
        resolution = min(problem.resolution_rad, length / max(problem.straight_min_states - 1, 1) + 1e-12)
        if v.segment_clear(problem.start, problem.goal, resolution):
            path = np.stack([problem.start, problem.goal])
            d = ApproachDiagnostics(
                name, "straight", "ok", time.perf_counter() - t0, path_length(path), False, 2, v.n_checks - checks0
            )
            return ApproachOutcome(path, d), False
        return None, True


class Straight(ApproachPlanner):
    name = "straight"
    summary = "the straight joint segment from the start to the pre-grasp, or no path"

    def solve(self, problem: ApproachProblem) -> ApproachOutcome:
        t0 = time.perf_counter()
        checks0 = problem.validity.n_checks
        outcome, _ = StraightLine.run(problem, self.name, t0)
        if outcome is not None:
            return outcome
        checks = problem.validity.n_checks - checks0
        d = ApproachDiagnostics(
            self.name,
            "",
            "no_path",
            time.perf_counter() - t0,
            float("nan"),
            True,
            0,
            checks,
            "the straight joint segment is in collision",
        )
        return ApproachOutcome(None, d)
