"""grasp_opt: grasp synthesis from partial point clouds (Saxena, Wong & Ng 2008, and beyond).

Never imports ``sim``: the planner works on a real robot, where there is no simulator.
"""

from grasp_opt.errors import GraspOptError, ModelFileError, ObservationError, PlannerInputError
from grasp_opt.observation import Observation

__all__ = ["GraspOptError", "ModelFileError", "Observation", "ObservationError", "PlannerInputError"]
