"""The clearance checker every method and the planner share: the robot's links against the denoised cloud.

The fingers are left out at the grasp (they are meant to touch the object; the score judges how), the other
links keep :attr:`grasp_opt.config.PlannerConfig.collision_margin` (m) from every cloud point.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from kinematics import CollisionChecker, Robot

__all__ = ["COLLISION_MARGIN_M", "OCTREE_RESOLUTION_M", "ClearanceSettings", "clearance_checker"]

COLLISION_MARGIN_M = 0.005  #: the non-finger links' clearance to every cloud point (m), by default
OCTREE_RESOLUTION_M = 0.01  #: the cloud octree's leaf size (m), by default


class ClearanceSettings(Protocol):
    """What the checker reads of a :class:`grasp_opt.PlannerConfig` (metres)."""

    collision_margin: float
    octree_resolution: float


def clearance_checker(
    robot: Robot,
    cloud: np.ndarray | None,
    config: ClearanceSettings | None = None,
    include_fingers: bool = False,
    obstacles_from: CollisionChecker | None = None,
) -> CollisionChecker:
    """``robot``'s non-finger links (and the fingers, with no margin, when ``include_fingers``) against a
    denoised cloud, with the clearance margin. At the grasp the fingers are left out: they are meant to touch
    the object (the learned score judges how). ``obstacles_from`` reuses another checker's cloud octree
    instead of building one from ``cloud``."""
    margin = COLLISION_MARGIN_M if config is None else config.collision_margin
    resolution = OCTREE_RESOLUTION_M if config is None else config.octree_resolution
    fingers = set(robot.metadata.finger_bodies)
    margins = {b: (0.0 if b in fingers else margin) for b in set(robot.geometry_bodies)}
    checker = CollisionChecker(robot, link_margins=margins, include_fingers=include_fingers)
    if obstacles_from is not None:
        checker.add_obstacles_from(obstacles_from)
    elif cloud is not None and len(cloud):  # an empty cloud (every point taken out as the target's) holds nothing
        checker.add_point_cloud("cloud", cloud, resolution)
    return checker
