"""sim: the stand-in for the lab. Objects, scenes, simulated sensors and the MuJoCo grasp-and-lift harness.

Ground truth lives here and only here; the planner (``grasp_opt``) never imports this package.
Importing ``sim`` sets ``MUJOCO_GL=egl`` unless the variable is already set, so offscreen rendering works on
a machine without a display.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from sim.errors import ObjectError, SceneError, SimError  # noqa: E402
from sim.physics import PhysicsConfig  # noqa: E402

__all__ = ["ObjectError", "PhysicsConfig", "SceneError", "SimError"]
