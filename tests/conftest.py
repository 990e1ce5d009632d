"""Shared fixtures. Robots are loaded once per session (loading parses the model files)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from robots import robot_names

os.environ.setdefault("MUJOCO_GL", "egl")
# benchmarks/ is a folder of the clone, not installed: importable, after the installed packages (which the tests
# exercise), for the tests and the docs' code that use it
sys.path.append(str(Path(__file__).resolve().parents[1]))

ROBOT_NAMES = robot_names()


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
