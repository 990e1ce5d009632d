"""Shared fixtures. Robots are loaded once per session (loading parses the model files). ``recorded`` gives
the recorded observations of tests/data/recorded/ (simulated scenes written to ``.npz``: no simulator needed)."""

from __future__ import annotations

import functools
import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

from robots import robot_names

os.environ.setdefault("MUJOCO_GL", "egl")
# benchmarks/ is a folder of the clone, not installed: importable, after the installed packages (which the tests
# exercise), for the tests and the docs' code that use it
sys.path.append(str(Path(__file__).resolve().parents[1]))

ROBOT_NAMES = robot_names()

#: The longest tests, run first (longest first): in a parallel run (``make test``: xdist, worksteal) a long test
#: that starts last keeps one worker busy after the others are done, while short tests fill in around the long
#: ones started early. ``(file, test name prefix)``; whole files where their tests share a module fixture.
LONGEST_FIRST = (
    ("test_tutorials.py", "test_tutorial_runs[dataset_and_training]"),
    ("test_dataset_ray.py", ""),
    ("test_tutorials.py", "test_tutorial_runs[benchmarks"),
    ("test_dataset_interrupt.py", ""),
    ("test_runner.py", ""),  # with the validation meshes (GRASP_OPT_VALIDATION); skipped without
    ("test_wall_clock.py", ""),
    ("test_docs.py", ""),
    ("test_learning.py", ""),
    ("test_harness_calibration.py", ""),
    ("test_approach_planning.py", ""),
)


def pytest_collection_modifyitems(config, items):
    def rank(item) -> int:
        for k, (file, prefix) in enumerate(LONGEST_FIRST):
            if item.path.name == file and item.name.startswith(prefix):
                return k
        return len(LONGEST_FIRST)

    items.sort(key=rank)  # stable: the collection order otherwise


@pytest.fixture(scope="session", params=ROBOT_NAMES)
def robot(request):
    from kinematics import load_robot

    return load_robot(request.param)


@pytest.fixture(scope="session")
def wam():
    from kinematics import load_robot

    return load_robot("wam_barrett")


@pytest.fixture(scope="session")
def katana():
    from kinematics import load_robot

    return load_robot("katana_gripper")


RECORDED = Path(__file__).resolve().parent / "data" / "recorded"


@functools.cache
def _robot(name: str):
    from kinematics import load_robot

    return load_robot(name)


def load_recorded(name: str):
    """``(robot, observation, entry)`` of the recorded observation ``name`` (tests/data/recorded/README.md): the
    robot placed at the scene's base pose, the observation as :meth:`Observation.load` reads it, and its entry
    in recorded.json (robot, scene kind, seed, target class)."""
    from grasp_opt import Observation

    entry = json.loads((RECORDED / "recorded.json").read_text())[name]
    robot = _robot(entry["robot"]).placed(np.array(entry["transform_base_to_world"]))
    return robot, Observation.load(RECORDED / f"{name}.npz"), entry


@pytest.fixture(scope="session")
def recorded():
    """:func:`load_recorded`, each observation read once per session."""
    return functools.cache(load_recorded)


@pytest.fixture(scope="session")
def recorded_plan(recorded):
    """``plan(name, method="paper", seed=5) -> (robot, observation, planner, result)`` on a recorded observation:
    one :class:`~grasp_opt.GraspPlanner` (default model and configuration) per observation, each plan made once
    per session and shared by the tests that read it."""
    from grasp_opt import GraspPlanner

    planners, plans = {}, {}

    def plan(name: str, method: str = "paper", seed: int = 5):
        robot, obs, _ = recorded(name)
        if name not in planners:
            planners[name] = GraspPlanner(robot)
        if (name, method, seed) not in plans:
            plans[name, method, seed] = planners[name].plan(obs, seed=seed, method=method)
        return robot, obs, planners[name], plans[name, method, seed]

    return plan


#: Python code that makes the simulator's packages (the sim extra's) unimportable, as where the planner alone is
#: installed: run it first in a subprocess (``python -c`` with it and then the code); ``BLOCKED`` may be extended.
BLOCK_SIMULATOR = """
import importlib.abc
import sys

BLOCKED = {"mujoco", "mink", "daqp", "trimesh", "coacd"}


class _NotInstalled(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r} (blocked by the test)", name=name)
        return None


sys.meta_path.insert(0, _NotInstalled())
"""


@pytest.fixture(scope="session")
def block_simulator() -> str:
    """:data:`BLOCK_SIMULATOR`."""
    return BLOCK_SIMULATOR
