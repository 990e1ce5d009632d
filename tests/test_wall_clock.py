"""No result depends on wall clock: the same (recorded) observation gives the same grasp on an idle and on a loaded
machine."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from grasp_opt import GraspPlanner


class Hogs:
    """Busy processes, two per core, for the duration of a ``with`` block: the planner runs several times slower."""

    def __enter__(self):
        spin = [sys.executable, "-c", "while True: pass"]
        self.procs = [subprocess.Popen(spin) for _ in range(2 * (os.cpu_count() or 1))]
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
            p.wait(5)


@pytest.mark.parametrize("method", ["geometric", "paper"])
def test_a_loaded_machine_plans_the_same_grasp(method, recorded):
    robot, obs, _ = recorded("wam_single_block_3")
    planner = GraspPlanner(robot)
    # a quarter of the default sampling budget: the same steps, and a short time under the hogs (which also slow
    # every other test running beside this one)
    idle = planner.plan(obs, seed=3, method=method, budget=60)
    with Hogs():
        loaded = planner.plan(obs, seed=3, method=method, budget=60)
    assert idle.ok and loaded.ok
    assert sum(loaded.timings.values()) > 1.3 * sum(idle.timings.values())  # the load did slow the planner
    np.testing.assert_array_equal(idle.theta, loaded.theta)
    np.testing.assert_array_equal(idle.plan.path, loaded.plan.path)
