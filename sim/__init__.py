"""sim: the stand-in for the lab. Objects, scenes, simulated sensors and the MuJoCo grasp-and-lift harness.

Ground truth lives here and only here; the planner (``grasp_opt``) never imports this package.
Importing ``sim`` sets ``MUJOCO_GL=egl`` unless the variable is already set, so offscreen rendering works on
a machine without a display.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from sim.errors import ObjectError, SceneError, SimError  # noqa: E402
from sim.harness import DisturbanceOutcome, TrialConfig, TrialOutcome, run_disturbance_trial, run_trial  # noqa: E402
from sim.mesh_objects import load_mesh_object  # noqa: E402
from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES, make_object  # noqa: E402
from sim.physics import PhysicsConfig  # noqa: E402
from sim.scene import SCENE_KINDS, GroundTruth, Scene, make_scene  # noqa: E402
from sim.sensors import DepthCameraConfig, RgbCameraConfig  # noqa: E402

__all__ = [
    "NOVEL_CLASSES",
    "SCENE_KINDS",
    "TRAINING_CLASSES",
    "DepthCameraConfig",
    "DisturbanceOutcome",
    "GroundTruth",
    "ObjectError",
    "PhysicsConfig",
    "RgbCameraConfig",
    "Scene",
    "SceneError",
    "SimError",
    "TrialConfig",
    "TrialOutcome",
    "load_mesh_object",
    "make_object",
    "make_scene",
    "run_disturbance_trial",
    "run_trial",
]
