"""Scenes: a table in front of the robot, objects at random poses, the sensors; and their ground truth.

``make_scene(kind, robot, seed)`` with kinds ``single``, ``clutter_terrain``, ``clutter_kitchen`` and
``dishwasher``. Objects are placed with non-overlapping footprints (they may touch), dropped from 2 mm,
and settled for 0.6 s of physics; the settled poses are the scene's ground truth. The same seed gives the
same scene.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from grasp_opt import Observation
from kinematics import Robot, load_robot
from sim.errors import SceneError
from sim.layout import Layout, layout_for
from sim.mjcf import MjcfBuilder
from sim.mujoco_state import body_pose, mat_to_quat, set_robot_ctrl, set_robot_qpos
from sim.objects import ObjectSpec
from sim.physics import PhysicsConfig
from sim.scene_kinds import scene_kind, scene_kind_names
from sim.sensors import ROBOT_GROUP, DepthCameraConfig, RgbCameraConfig, capture_depth

__all__ = ["GroundTruth", "PlacedObject", "Scene", "make_scene", "SCENE_KINDS"]

SCENE_KINDS = scene_kind_names()  # the built-in kinds
SETTLE_S = 0.6


@dataclass
class PlacedObject:
    spec: ObjectSpec
    body: str  # MuJoCo body name
    transform_object_to_world: np.ndarray  # settled pose


@dataclass
class GroundTruth:
    """What only evaluation may use: per-pixel object index on the depth grid (-1: none), object poses."""

    object_index: np.ndarray  # (H, W) int
    transform_object_to_world: list[np.ndarray]
    objects: list[ObjectSpec]
    target: int

    def target_mask(self, index: int | None = None) -> np.ndarray:
        """Boolean mask of an object's pixels on the depth grid (default: the scene's target)."""
        return self.object_index == (self.target if index is None else index)


@dataclass
class Scene:
    kind: str
    seed: int
    robot: Robot
    layout: Layout
    objects: list[PlacedObject]
    target: int
    physics: PhysicsConfig
    static_xml: list[str]  # static scene parts (table, terrain, rack) as MJCF
    depth_config: DepthCameraConfig = field(default_factory=DepthCameraConfig)
    rgb_config: RgbCameraConfig = field(default_factory=RgbCameraConfig)
    transform_camera_to_world: np.ndarray = field(default_factory=lambda: np.eye(4))
    _models: dict = field(default_factory=dict, repr=False)

    # ------------------------------------------------------------------ models
    @property
    def transform_rgb_camera_to_world(self) -> np.ndarray:
        T = self.transform_camera_to_world.copy()
        T[:3, 3] += T[:3, 0] * self.rgb_config.baseline
        return T

    def build_xml(self, mode: str, object_poses: list[np.ndarray] | None = None) -> str:
        """MJCF of the scene with the whole robot (``arm``) or the hand alone on a mocap body (``floating``)."""
        b = MjcfBuilder(f"{self.kind}_{self.seed}_{mode}", self.physics)
        if mode == "arm":
            b.add_robot(self.robot, self.layout.transform_base_to_world)
        elif mode == "floating":
            T = np.eye(4)
            T[:3, 3] = self.layout.region_centre + [0.0, 0.0, 1.0]
            b.add_floating_hand(self.robot, T)
        else:
            raise SceneError(f"mode must be 'arm' or 'floating'; got {mode!r}")
        for el in b.worldbody:  # robot geometry in its own group: the depth camera's self-filter
            for g in el.iter("geom"):
                g.set("group", str(ROBOT_GROUP))
        b.add_table(self.layout.table_half_extents, [self.layout.region_centre[0], 0.0, 0.0])
        b.add_floor(z=-0.75, group=3)  # catches what falls off the table; not drawn in RGB (render time)
        for s in self.static_xml:
            b.add_xml(s)
        for i, obj in enumerate(self.objects):
            T = obj.transform_object_to_world if object_poses is None else object_poses[i]
            q = mat_to_quat(T[:3, :3])
            for a in obj.spec.mjcf_assets(obj.body):
                b.add_asset(a)
            b.add_xml(obj.spec.mjcf_body(obj.body, T[:3, 3], q, self.physics.condim, self.physics.torsional_friction))
        b.add_camera("depth_camera", self.transform_camera_to_world, self.depth_config.vfov_deg)
        b.add_camera("rgb_camera", self.transform_rgb_camera_to_world, self.rgb_config.vfov_deg)
        b.add_default_lights()
        return b.to_xml()

    def model(self, mode: str = "arm"):
        """The compiled MuJoCo model of the scene in ``mode`` (cached)."""
        import mujoco

        if mode not in self._models:
            self._models[mode] = mujoco.MjModel.from_xml_string(self.build_xml(mode))
        return self._models[mode]

    def initial_data(self, mode: str = "arm"):
        """MjData at the scene's settled state, the arm at home (or the floating hand parked above)."""
        import mujoco

        model = self.model(mode)
        data = mujoco.MjData(model)
        if mode == "arm":
            set_robot_qpos(model, data, self.robot, self.robot.theta_home)
            set_robot_ctrl(model, data, self.robot, self.robot.theta_home)
        mujoco.mj_forward(model, data)
        return data

    def object_body_ids(self, model) -> list[int]:
        return [model.body(o.body).id for o in self.objects]

    # ------------------------------------------------------------------ sensing
    def observe(self, seed: int | None = None, with_rgb: bool = True, target_mask: bool = True):
        """Capture depth (+ RGB) from the scene at rest; returns ``(Observation, GroundTruth)``.

        The observation is what the planner may see; the mask (when ``target_mask``) comes from the
        ground truth and stands in for an object detector.
        """
        import mujoco

        model = self.model("arm")
        data = self.initial_data("arm")
        rng = np.random.default_rng([self.seed, 7 if seed is None else seed])
        frame = capture_depth(model, data, self.depth_config, self.transform_camera_to_world, rng)
        body_of_geom = model.geom_bodyid
        ids = self.object_body_ids(model)
        lookup = {b: i for i, b in enumerate(ids)}
        gid = frame.geom_id.reshape(-1)
        obj_index = np.array([lookup.get(int(body_of_geom[g]), -1) if g >= 0 else -1 for g in gid]).reshape(
            frame.depth.shape
        )
        truth = GroundTruth(
            obj_index, [o.transform_object_to_world for o in self.objects], [o.spec for o in self.objects], self.target
        )
        rgb = None
        if with_rgb:
            from sim.render import render_rgb

            rgb = render_rgb(model, data, "rgb_camera", self.rgb_config.width, self.rgb_config.height)
        mask = truth.target_mask() if target_mask else None
        obs = Observation.from_depth(
            frame.depth,
            self.depth_config.K,
            self.transform_camera_to_world,
            rgb=rgb,
            mask=mask,
            rgb_K=self.rgb_config.K if with_rgb else None,
            transform_rgb_camera_to_world=self.transform_rgb_camera_to_world if with_rgb else None,
        )
        obs.metadata.update(
            {"dropped_dark": frame.dropped_dark, "dropped_grazing": frame.dropped_grazing, "scene": self.kind}
        )
        del mujoco
        return obs, truth


def make_scene(
    kind: str,
    robot: str | Robot,
    seed: int,
    physics: PhysicsConfig | None = None,
    depth_config: DepthCameraConfig | None = None,
    rgb_config: RgbCameraConfig | None = None,
    **options,
) -> Scene:
    """Build and settle a scene of ``kind`` (see :mod:`sim.scene_kinds`; ``options`` go to the kind:
    ``single`` takes ``object_class`` or ``mesh_object``, the clutter kinds and ``dishwasher`` take
    ``n_objects``). ``robot``: a built-in robot name, a robot folder, or a :class:`~kinematics.Robot`. The
    scene holds its own copy of the robot (``scene.robot``) with its base placed so that the objects are in
    its workspace; a ``Robot`` argument is left unchanged."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise SceneError(f"seed must be a non-negative integer; got {seed!r}")
    builder = scene_kind(kind)
    if isinstance(robot, Robot):
        source = robot
    elif isinstance(robot, str | Path):
        source = load_robot(robot)
    else:
        raise SceneError(
            f"robot must be a robot name, a robot folder or a kinematics.Robot; got {type(robot).__name__}"
        )
    robot = source.placed(source.transform_base_to_world)  # the scene's own instance; the argument is not modified
    given = {k: v for k, v in options.items() if v is not None}
    layout = builder.place(layout_for(robot), **given)
    robot.set_base(layout.transform_base_to_world)
    rng = np.random.default_rng([int(seed), builder.stream])
    contents = builder.build(rng, layout, **given)
    objects = [
        PlacedObject(s, f"object_{i}", T) for i, (s, T) in enumerate(zip(contents.specs, contents.poses, strict=True))
    ]
    physics = (physics or PhysicsConfig()).validate()
    depth_config, rgb_config = depth_config or DepthCameraConfig(), rgb_config or RgbCameraConfig()
    scene = Scene(
        kind,
        int(seed),
        robot,
        layout,
        objects,
        contents.target,
        physics,
        contents.static_xml,
        depth_config,
        rgb_config,
        layout.camera_pose(),
    )
    _settle(scene)
    return scene


def _settle(scene: Scene) -> None:
    """Let the objects come to rest (arm at home); store the settled poses; reject unstable scenes."""
    import mujoco

    model = scene.model("arm")
    data = scene.initial_data("arm")
    ids = scene.object_body_ids(model)
    for _ in range(int(SETTLE_S / model.opt.timestep)):
        mujoco.mj_step(model, data)
    if any(w.number for w in data.warning) or not np.all(np.isfinite(data.qpos)):
        raise SceneError(f"scene {scene.kind} seed {scene.seed} did not settle: MuJoCo warnings or NaN")
    for i, b in enumerate(ids):
        scene.objects[i].transform_object_to_world = body_pose(data, b)
    scene._models.clear()  # rebuild with the settled poses as the initial state
