"""Scripted grasps from ground truth, for tests and benchmarks of the harness (never for the planner)."""

from __future__ import annotations

import numpy as np

from kinematics import solve_ik
from sim.errors import SimError
from sim.scene import Scene

__all__ = ["top_down_grasp"]


def top_down_grasp(scene: Scene, above: float, dx: float = 0.0, index: int = 0) -> np.ndarray:
    """theta of a top-down grasp of object ``index`` closing across its middle (local y) dimension, the hand
    centre ``above`` metres over the object's centre (shifted ``dx`` along world x)."""
    T_o = scene.objects[index].transform_object_to_world
    a = np.array([0.0, 0.0, -1.0])
    c = T_o[:3, 1].copy()
    c[2] = 0.0
    c /= np.linalg.norm(c)
    T = np.eye(4)
    T[:3, :3] = np.c_[a, c, np.cross(a, c)]
    T[:3, 3] = T_o[:3, 3] + [dx, 0.0, above]
    res = solve_ik(scene.robot, T, seed=0)
    if not res.success:
        raise SimError(f"no IK for the scripted grasp ({res.position_error:.3f} m off)")
    return res.theta
