"""kinematics: robot models for grasp-opt (Pinocchio + coal), FK, IK, collision/distance and CasADi FK.

Depends on nothing else of grasp-opt. Frames are spelled in names (``transform_hand_to_world``); units are
metres and radians.
"""

from kinematics.closing_table import HandTable, hand_table, tripod_spread
from kinematics.collision import CollisionChecker, CollisionReport
from kinematics.errors import InputError, KinematicsError, RobotModelError, RobotNotFoundError
from kinematics.grasp_ik import GraspIK, grasp_poses, solve_grasp_ik
from kinematics.ik import PREGRASP_TOLERANCE, IKResult, IKTolerance, solve_ik
from kinematics.metadata import HandMetadata
from kinematics.reach import ReachMap, ReachResult, placement_problem, reach_check, reach_map
from kinematics.robot import JointLimits, Robot, load_robot

__all__ = [
    "PREGRASP_TOLERANCE",
    "CollisionChecker",
    "CollisionReport",
    "GraspIK",
    "HandMetadata",
    "HandTable",
    "IKResult",
    "IKTolerance",
    "InputError",
    "JointLimits",
    "KinematicsError",
    "ReachMap",
    "ReachResult",
    "Robot",
    "RobotModelError",
    "RobotNotFoundError",
    "grasp_poses",
    "hand_table",
    "load_robot",
    "placement_problem",
    "reach_check",
    "reach_map",
    "solve_grasp_ik",
    "solve_ik",
    "tripod_spread",
]
