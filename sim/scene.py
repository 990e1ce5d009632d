"""Scenes: a table in front of the robot, objects at random poses, the sensors; and their ground truth.

``make_scene(kind, robot, seed)`` with kinds ``single``, ``clutter_terrain``, ``clutter_kitchen`` and
``dishwasher``. Objects are placed with non-overlapping footprints (they may touch), dropped from 2 mm,
and settled for 0.6 s of physics; the settled poses are the scene's ground truth. The same seed gives the
same scene.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from grasp_opt.observation import Observation
from kinematics import Robot
from sim.errors import SceneError
from sim.layout import Layout, layout_for
from sim.mjcf import MjcfBuilder
from sim.objects import NOVEL_CLASSES, ObjectSpec, make_object
from sim.physics import PhysicsConfig
from sim.robot_view import set_robot_qpos
from sim.sensors import ROBOT_GROUP, DepthCameraConfig, RgbCameraConfig, capture_depth

__all__ = ["GroundTruth", "PlacedObject", "Scene", "make_scene", "SCENE_KINDS"]

SCENE_KINDS = ("single", "clutter_terrain", "clutter_kitchen", "dishwasher")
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
            q = Rotation.from_matrix(T[:3, :3]).as_quat()[[3, 0, 1, 2]]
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
            home_ctrl(model, data, self.robot, self.robot.theta_home)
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
        truth = GroundTruth(obj_index, [o.transform_object_to_world for o in self.objects],
                            [o.spec for o in self.objects], self.target)  # fmt: skip
        rgb = None
        if with_rgb:
            from sim.render import render_rgb

            rgb = render_rgb(model, data, "rgb_camera", self.rgb_config.width, self.rgb_config.height)
        mask = truth.target_mask() if target_mask else None
        obs = Observation.from_depth(
            frame.depth, self.depth_config.K, self.transform_camera_to_world, rgb=rgb, mask=mask,
            rgb_K=self.rgb_config.K if with_rgb else None,
            transform_rgb_camera_to_world=self.transform_rgb_camera_to_world if with_rgb else None,
        )  # fmt: skip
        obs.metadata.update(
            {"dropped_dark": frame.dropped_dark, "dropped_grazing": frame.dropped_grazing, "scene": self.kind}
        )
        del mujoco
        return obs, truth


def home_ctrl(model, data, robot: Robot, theta) -> None:
    """Set the arm's and hand's actuator targets to ``theta``."""
    meta = robot.metadata
    for name, v in zip(meta.arm_actuators, theta[: robot.n_arm], strict=True):
        data.ctrl[model.actuator(name).id] = v
    for d, v in zip(meta.hand_dofs, theta[robot.n_arm :], strict=True):
        data.ctrl[model.actuator(d.actuator).id] = v


# ---------------------------------------------------------------------------- placement
def _footprint(spec: ObjectSpec, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """2-D oriented footprint (centre, axes (2, 2), half sizes) of an object placed at ``T``."""
    pts = np.vstack([p.object_points() for p in spec.parts]) @ T[:3, :3].T
    yaw_axes = T[:2, :2]
    local = pts[:, :2] @ yaw_axes
    half = (local.max(0) - local.min(0)) / 2
    centre = T[:2, 3] + yaw_axes @ ((local.max(0) + local.min(0)) / 2)
    return centre, yaw_axes, half


def _overlap(a, b, gap: float) -> bool:
    (ca, Ra, ha), (cb, Rb, hb) = a, b
    d = cb - ca
    for axis in (*Ra.T, *Rb.T):
        ra = np.sum(np.abs(Ra.T @ axis) * ha)
        rb = np.sum(np.abs(Rb.T @ axis) * hb)
        if abs(d @ axis) > ra + rb + gap:
            return False
    return True


def _pose(x: float, y: float, z: float, yaw: float, R0: np.ndarray | None = None) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix() @ (np.eye(3) if R0 is None else R0)
    T[:3, 3] = [x, y, z]
    return T


def _resting_z(spec: ObjectSpec, R: np.ndarray, floor: float = 0.0) -> float:
    pts = np.vstack([p.object_points() for p in spec.parts]) @ R.T
    return floor - pts[:, 2].min() + 0.002


def _place(
    rng,
    specs: list[ObjectSpec],
    layout: Layout,
    region_scale: float = 1.0,
    tries: int = 200,
    clutter_margin: float = 0.0,
):
    """Poses for ``specs``: the first (the target) within the workspace region (scaled), the others within
    the region grown by ``clutter_margin`` metres on every side (clutter may lie out of the robot's reach)."""
    placed, prints = [], []
    cx, cy = layout.region_centre[:2]
    for k, spec in enumerate(specs):
        grow = 0.0 if k == 0 else clutter_margin
        hx = (layout.region_x[1] - layout.region_x[0]) / 2 * region_scale + grow
        hy = (layout.region_y[1] - layout.region_y[0]) / 2 * region_scale + grow
        for _ in range(tries):
            yaw = rng.uniform(-np.pi, np.pi)
            R = Rotation.from_euler("z", yaw).as_matrix()
            T = _pose(cx + rng.uniform(-hx, hx), cy + rng.uniform(-hy, hy), _resting_z(spec, R), yaw)
            fp = _footprint(spec, T)
            if not any(_overlap(fp, other, 0.005) for other in prints):
                placed.append(T)
                prints.append(fp)
                break
        else:
            raise SceneError(f"could not place {spec.name} without overlap in {tries} tries; use fewer objects")
    return placed


# ---------------------------------------------------------------------------- scene kinds
def _static_box(name, half, pos, rgba="0.5 0.5 0.5 1", quat="1 0 0 0") -> str:
    return (
        f'<geom name="{name}" type="box" size="{half[0]:g} {half[1]:g} {half[2]:g}" pos="{pos[0]:g} {pos[1]:g} '
        f'{pos[2]:g}" quat="{quat}" rgba="{rgba}" condim="4"/>'
    )


def make_scene(
    kind: str,
    robot: Robot,
    seed: int,
    object_class: str | None = None,
    mesh_object: ObjectSpec | None = None,
    n_objects: int | None = None,
    physics: PhysicsConfig | None = None,
    depth_config: DepthCameraConfig | None = None,
    rgb_config: RgbCameraConfig | None = None,
) -> Scene:
    """Build and settle a scene. ``single`` takes ``object_class`` (default: a random novel class) or a
    ``mesh_object`` (see :func:`sim.mesh_objects.load_mesh_object`); the clutter kinds take ``n_objects``
    (default 6-8, always more than five). The scene holds its own copy of the robot (``scene.robot``) with
    its base placed so that the objects are in its workspace; the ``robot`` argument is left unchanged."""
    if kind not in SCENE_KINDS:
        raise SceneError(f"unknown scene kind {kind!r}; kinds: {', '.join(SCENE_KINDS)}")
    rng = np.random.default_rng([seed, SCENE_KINDS.index(kind)])
    robot = Robot(robot.folder)  # the scene's own instance, placed at its base; the argument is not modified
    layout = layout_for(robot)
    robot.set_base(layout.transform_base_to_world)
    static: list[str] = []
    if kind == "single":
        if mesh_object is not None:
            specs = [mesh_object]
        else:
            cls = object_class or NOVEL_CLASSES[int(rng.integers(len(NOVEL_CLASSES)))]
            specs = [make_object(cls, int(rng.integers(1 << 30)), name="object_0")]
        poses = _place(rng, specs, layout, region_scale=0.6)
        target = 0
    elif kind in ("clutter_terrain", "clutter_kitchen"):
        n = n_objects if n_objects is not None else int(rng.integers(6, 9))
        if n < 6:
            raise SceneError(f"clutter scenes hold more than five objects; got n_objects={n}")
        if kind == "clutter_terrain":
            pool, target_classes = (
                ("rock", "cardboard_tube", "ball", "apple", "block", "robot_arm_link"),
                ("cardboard_tube", "rock"),
            )
            for k in range(4):  # uneven ground: low static bumps
                x = layout.region_centre[0] + rng.uniform(-0.3, 0.3)
                y = rng.uniform(-0.45, 0.45)
                static.append(_static_box(f"terrain_{k}", (rng.uniform(0.03, 0.08), rng.uniform(0.03, 0.08), 0.006),
                                          (x, y, 0.006), "0.45 0.38 0.3 1"))  # fmt: skip
        else:
            pool, target_classes = ("plate", "bowl", "mug", "block", "apple"), ("plate", "bowl")
        first = target_classes[int(rng.integers(2))]
        classes = [first] + [pool[int(rng.integers(len(pool)))] for _ in range(n - 1)]
        specs = []
        for i, c in enumerate(classes):
            size = "small" if c in ("plate", "bowl", "block") and kind == "clutter_kitchen" and i > 0 else None
            specs.append(make_object(c, int(rng.integers(1 << 30)), size=size, name=f"object_{i}"))
        poses = _place(rng, specs, layout, region_scale=1.0, clutter_margin=0.2)
        target = 0
    else:  # dishwasher
        n = n_objects if n_objects is not None else int(rng.integers(3, 5))
        if n < 3:
            raise SceneError(f"dishwasher scenes hold three or more items; got n_objects={n}")
        specs, poses, static = _dishwasher(rng, layout, n)
        target = 0
    objects = [PlacedObject(s, f"object_{i}", T) for i, (s, T) in enumerate(zip(specs, poses, strict=True))]
    for i, o in enumerate(objects):
        if o.spec.name != o.body:
            objects[i] = PlacedObject(o.spec, f"object_{i}", o.transform_object_to_world)
    physics = (physics or PhysicsConfig()).validate()
    depth_config, rgb_config = depth_config or DepthCameraConfig(), rgb_config or RgbCameraConfig()
    scene = Scene(kind, seed, robot, layout, objects, target, physics, static, depth_config, rgb_config,
                  layout.camera_pose())  # fmt: skip
    _settle(scene)
    return scene


def _dishwasher(rng, layout: Layout, n: int):
    """A rack (base grid + rows of vertical tines) with plates standing in slots, bowls and mugs tilted."""
    cx, cy = layout.region_centre[:2]
    static = [_static_box("rack_base", (0.16, 0.22, 0.004), (cx, cy, 0.004), "0.8 0.8 0.85 1")]
    slots_y = np.linspace(cy - 0.16, cy + 0.16, 9)
    for k, y in enumerate(slots_y):
        for j, dx in enumerate((-0.06, 0.06)):
            static.append(
                f'<geom name="tine_{k}_{j}" type="capsule" size="0.003 0.025" pos="{cx + dx:g} {y:g} 0.033" '
                'rgba="0.8 0.8 0.85 1" condim="4"/>'
            )
    kinds = ["plate"] + [("plate", "bowl", "mug")[int(rng.integers(3))] for _ in range(n - 1)]
    # the target (first) goes in one of the middle slots, within the robot's reach
    middle = len(slots_y) // 2 - 1
    free_slots = [s for s in rng.permutation(len(slots_y) - 1) if s not in (middle, middle + 1)]
    free_slots.append(middle + int(rng.integers(2)))
    specs, poses = [], []
    for i, c in enumerate(kinds):
        spec = make_object(c, int(rng.integers(1 << 30)), size="small" if c != "plate" else "medium",
                           name=f"object_{i}")  # fmt: skip
        slot = int(free_slots.pop())
        y = (slots_y[slot] + slots_y[slot + 1]) / 2
        tilt = rng.uniform(-0.15, 0.15)
        if c == "plate":  # standing on its rim between two rows of tines
            R0 = Rotation.from_euler("x", np.pi / 2 + tilt).as_matrix()
        elif c == "bowl":
            R0 = Rotation.from_euler("x", np.pi / 2 + 0.4 + tilt).as_matrix()
        else:
            R0 = Rotation.from_euler("x", np.pi + tilt).as_matrix()  # mug upside down
        z = _resting_z(spec, R0, floor=0.008)
        T = np.eye(4)
        T[:3, :3] = R0
        T[:3, 3] = [cx + rng.uniform(-0.01, 0.01), y, z]
        specs.append(spec)
        poses.append(T)
    return specs, poses, static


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
        T = np.eye(4)
        T[:3, :3] = data.xmat[b].reshape(3, 3)
        T[:3, 3] = data.xpos[b]
        scene.objects[i].transform_object_to_world = T
    scene._models.clear()  # rebuild with the settled poses as the initial state
