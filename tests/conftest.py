"""Shared fixtures. Robots are loaded once per session (loading parses the model files)."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

ROBOT_NAMES = ["katana_gripper", "wam_barrett"]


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
