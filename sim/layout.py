"""Where the robot, the table, the workspace and the cameras go in a scene (world frame, metres).

The world origin is the centre of the table top (z up). The robot stands behind the table at -x, the
sensors look at the workspace from +x (the robot sees the front faces of the objects, as in the paper's lab).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Robot

__all__ = ["Layout", "layout_for", "look_at"]


@dataclass(frozen=True)
class Layout:
    transform_base_to_world: np.ndarray
    region_x: tuple[float, float]  # where object centres go
    region_y: tuple[float, float]
    table_half_extents: tuple[float, float, float] = (0.45, 0.6, 0.05)

    @property
    def region_centre(self) -> np.ndarray:
        return np.array([np.mean(self.region_x), np.mean(self.region_y), 0.0])

    def camera_pose(self, distance: float = 0.85, height: float = 0.55) -> np.ndarray:
        """Depth camera pose (OpenCV convention), on the +x side looking down at the workspace centre."""
        target = self.region_centre + [0.0, 0.0, 0.03]
        eye = target + np.array([np.sqrt(max(distance**2 - height**2, 0.01)), 0.0, height])
        return look_at(eye, target)


def look_at(eye, target, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """``transform_camera_to_world`` of an OpenCV camera at ``eye`` looking at ``target``."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, float))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, :3] = np.c_[x, y, z]
    T[:3, 3] = eye
    return T


_BUILT_IN = {
    "wam_barrett": ((-0.62, 0.0, -0.2), (-0.2, 0.12), (-0.2, 0.2)),
    # the Katana's base 10 cm above the table top (on a mount): its hand pointing straight down reaches no higher
    # than 0.105 m above its base 0.25 m out (robots/katana_gripper/README.md, "Workspace"): standing on the table
    # top it could not lift a top-down grasp 10 cm
    "katana_gripper": ((-0.36, 0.0, 0.10), (-0.17, -0.07), (-0.08, 0.08)),
}


def layout_for(robot: Robot) -> Layout:
    """The layout of a built-in robot, or one derived from the reach of a user robot."""
    if robot.name in _BUILT_IN:
        base, rx, ry = _BUILT_IN[robot.name]
    else:
        saved = robot.transform_base_to_world
        robot.set_base(np.eye(4))
        rng = np.random.default_rng(0)
        reach = max(np.linalg.norm(robot.hand_pose(t)[:2, 3]) for t in robot.random_theta(rng, 200))
        robot.set_base(saved)
        base = (-0.7 * reach, 0.0, 0.0)
        rx = (-0.7 * reach + 0.35 * reach, -0.7 * reach + 0.6 * reach)
        ry = (-0.2 * reach, 0.2 * reach)
    T = np.eye(4)
    T[:3, 3] = base
    return Layout(T, rx, ry)
