"""grasp_opt: grasp synthesis from partial point clouds (Saxena, Wong & Ng 2008, and beyond).

Never imports ``sim``: the planner works on a real robot, where there is no simulator.
"""

from grasp_opt.config import PlannerConfig
from grasp_opt.errors import (
    DatasetError,
    GraspOptError,
    ImplausibleInputWarning,
    ModelFileError,
    ObservationError,
    PlannerInputError,
    TrainingDataError,
)
from grasp_opt.methods import GraspMethod, PlanContext, ScoredGrasps, get_method, method_names, register_method
from grasp_opt.methods.geometric import by_direction
from grasp_opt.methods.sampler import SamplerConfig
from grasp_opt.methods.section_grasps import PointObject, SectionGrasp, least_width, section_grasps
from grasp_opt.methods.wall_grasps import WallGraspConfig, wall_grasps
from grasp_opt.perception.camera_pose import SupportPose, pose_from_support
from grasp_opt.perception.observation import Observation
from grasp_opt.perception.segmentation import Segmentation, SegmenterConfig, segment, with_target
from grasp_opt.plan import GraspPlan
from grasp_opt.planner import DEFAULT_METHOD, GraspPlanner
from grasp_opt.refine import RefineConfig  # importing it registers paper_refined and geometric_refined
from grasp_opt.refine import refine as refine_grasps  # any method's scored rows refined (grasp_opt.refine.refine)
from grasp_opt.registry import Registry
from grasp_opt.result import GraspResult
from grasp_opt.score.datasets import (
    SHARD_VERSION,
    load_dataset,
    load_datasets,
    reduced_rgb,
    shard_files,
    shard_path,
    write_shard,
)
from grasp_opt.score.heuristic import NoTrainedModelWarning, heuristic_model
from grasp_opt.score.model import GraspModel

__all__ = [
    "DEFAULT_METHOD",
    "DatasetError",
    "GraspMethod",
    "GraspModel",
    "GraspOptError",
    "GraspPlan",
    "GraspPlanner",
    "GraspResult",
    "ImplausibleInputWarning",
    "ModelFileError",
    "NoTrainedModelWarning",
    "Observation",
    "ObservationError",
    "PlannerConfig",
    "PointObject",
    "PlannerInputError",
    "RefineConfig",
    "refine_grasps",
    "Registry",
    "SectionGrasp",
    "Segmentation",
    "SegmenterConfig",
    "SamplerConfig",
    "SupportPose",
    "WallGraspConfig",
    "TrainingDataError",
    "ScoredGrasps",
    "PlanContext",
    "by_direction",
    "get_method",
    "heuristic_model",
    "least_width",
    "load_dataset",
    "load_datasets",
    "method_names",
    "pose_from_support",
    "reduced_rgb",
    "register_method",
    "section_grasps",
    "segment",
    "shard_files",
    "shard_path",
    "wall_grasps",
    "with_target",
    "write_shard",
    "SHARD_VERSION",
]
