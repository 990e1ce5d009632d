"""Objects come to rest on the table, sizes are in range; every scene kind builds and observes."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from grasp_opt import Observation
from sim.errors import SceneError
from sim.objects import CLASSES, NOVEL_CLASSES, TRAINING_CLASSES, VALIDATION_CLASSES, make_object
from sim.scene import SCENE_KINDS, make_scene


def test_the_paper_classes_exist():
    assert len(NOVEL_CLASSES) == 13 and set(TRAINING_CLASSES) == {"plate", "bowl", "block"}
    assert not set(NOVEL_CLASSES) & set(TRAINING_CLASSES)


def test_validation_shapes_are_neither_trained_nor_tested_and_leave_the_other_objects_alone():
    assert VALIDATION_CLASSES and not set(VALIDATION_CLASSES) & (set(NOVEL_CLASSES) | set(TRAINING_CLASSES))
    # an object's stream is seeded by its class's place in sorted(CLASSES): a shape sorting before another class
    # would change that class's objects, and with them every committed scene
    others = sorted(c for c in CLASSES if c not in VALIDATION_CLASSES)
    assert sorted(CLASSES)[: len(others)] == others


def test_the_upturned_bowl_is_a_hollow_dome_as_tall_as_0_8_to_1_of_its_radius():
    for seed in range(8):
        obj = make_object("upturned_bowl", seed)
        radius = obj.extents[0] / 2
        assert 0.085 - 1e-3 <= radius <= 0.12 + 1e-3 and abs(obj.extents[1] - obj.extents[0]) < 0.01
        # the flat bottom sits at sin(acos(0.4)) of the dome's height
        assert 0.8 * 0.916 * radius - 1e-3 <= obj.extents[2] <= 1.0 * radius + 1e-3
        assert 0.15 <= obj.mass <= 0.45
        pieces = [p for p in obj.parts if p.kind == "mesh"]
        assert len(pieces) == 80  # 5 bands x 16 sectors of the 4 mm shell, and the flat bottom
        # hollow: no piece holds the point 2 cm above the rim's centre
        centre = np.array([0.0, 0.0, -obj.extents[2] / 2 + 0.02])
        for p in pieces:
            v = p.vertices
            assert np.min(np.linalg.norm(v - centre, axis=1)) > 0.05


def test_the_visored_dome_is_a_dome_with_a_flat_peak_beyond_its_wall():
    for seed in range(8):
        obj = make_object("visored_dome", seed)
        pieces = [p for p in obj.parts if p.kind == "mesh"]
        (peak,) = [p for p in obj.parts if p.kind == "box"]
        assert len(pieces) == 80 and 0.25 <= obj.mass <= 0.5
        shell = np.vstack([p.vertices for p in pieces])
        middle = (shell[:, :2].min(0) + shell[:, :2].max(0)) / 2  # the object frame is centred on all its parts
        radius = np.max(np.linalg.norm(shell[:, :2] - middle, axis=1))
        assert 0.09 - 1e-3 <= radius <= 0.12 + 1e-3
        tip = peak.pos[0] + peak.size[0] - middle[0]  # the peak's outer edge, beyond the wall at its height
        floor = shell[:, 2].min()
        assert 0.02 - 1e-6 <= peak.pos[2] - floor <= 0.045 + 1e-6
        wall = radius * np.cos(np.arcsin((peak.pos[2] - floor) / (shell[:, 2].max() - floor)))
        assert 0.04 - 0.01 <= tip - wall <= 0.07 + 0.01 and 0.1 - 1e-6 <= 2 * peak.size[1] <= 0.15 + 1e-6


@pytest.mark.parametrize("cls", sorted(CLASSES))
def test_every_class_compiles_and_comes_to_rest(cls, wam):
    for seed in (0, 1):
        obj = make_object(cls, seed)
        assert obj.size_class in CLASSES[cls].sizes, (obj.size_class, obj.extents)
        assert 0.02 <= obj.mass <= 1.0
    scene = make_scene("single", wam, seed=3, object_class=cls)
    model, data = scene.model("arm"), scene.initial_data("arm")
    body = model.body(scene.objects[0].body).id
    for _ in range(250):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.linalg.norm(data.cvel[body]) < 0.05  # at rest (rad/s and m/s)
    assert data.xpos[body][2] > 0.0  # on the table, not through it


def test_same_seed_same_object_and_scene(katana):
    a, b = make_object("helmet", 5), make_object("helmet", 5)
    assert a == b or (a.extents == b.extents and a.mass == b.mass)
    s1, s2 = make_scene("clutter_kitchen", katana, 4), make_scene("clutter_kitchen", katana, 4)
    for o1, o2 in zip(s1.objects, s2.objects, strict=True):
        np.testing.assert_array_equal(o1.transform_object_to_world, o2.transform_object_to_world)


@pytest.mark.parametrize("kind", SCENE_KINDS)
def test_every_scene_kind_builds_and_observes(kind, robot):
    scene = make_scene(kind, robot, seed=1)
    if kind.startswith("clutter"):
        assert len(scene.objects) > 5
    if kind == "dishwasher":
        assert len(scene.objects) >= 3
    obs, truth = scene.observe()
    assert isinstance(obs, Observation) and obs.n_points > 1000
    assert obs.rgb.shape == (480, 640, 3) and obs.depth.shape == (144, 176)
    assert truth.target_mask().sum() > 20  # the target is seen
    assert obs.point_mask.sum() == truth.target_mask()[obs.depth > 0].sum()
    # the masked points are near the target object's true position
    centre = truth.transform_object_to_world[truth.target][:3, 3]
    assert np.linalg.norm(obs.target_points().mean(0) - centre) < 0.2


def test_each_scene_renders_its_own_image(katana):
    """Rendering caches a renderer per model; a new scene must never be drawn with another scene's."""
    images = []
    for seed in (0, 1, 0):
        obs, _ = make_scene("single", katana, seed=seed, object_class="box").observe()
        images.append(obs.rgb)
    assert np.array_equal(images[0], images[2]) and not np.array_equal(images[0], images[1])


def test_dishwasher_plates_settle_standing(katana):
    """The rack's tines hold its plates upright, as in a dishwasher: every plate settles within 20 degrees of
    vertical (with 5 cm tines, dinner plates leaned over by up to 50 degrees and lay too wide for the jaws)."""
    leans = []
    for seed in (70000, 70002, 70004, 70008):
        scene = make_scene("dishwasher", katana, seed=seed)
        for obj in scene.objects:
            if obj.spec.object_class == "plate":
                normal = obj.transform_object_to_world[:3, 2]  # the plate's axis: horizontal when it stands
                leans.append(np.degrees(np.arcsin(min(1.0, abs(normal[2])))))
    assert len(leans) >= 5
    assert max(leans) < 20.0, leans


def _dishwasher_fingerprint(seed: int, **options) -> str:
    """A hash of what the ``dishwasher`` kind builds for ``seed`` (before settling): items, poses, the rack."""
    import hashlib

    from kinematics import load_robot
    from sim.layout import layout_for
    from sim.scene_kinds import scene_kind

    robot = load_robot("katana_gripper")
    robot = robot.placed(robot.transform_base_to_world)
    layout = layout_for(robot)
    robot.set_base(layout.transform_base_to_world)
    kind = scene_kind("dishwasher")
    contents = kind.build(np.random.default_rng([seed, kind.stream]), layout, **options)
    h = hashlib.sha256()
    for spec, T in zip(contents.specs, contents.poses, strict=True):
        h.update(repr(spec).encode())
        h.update(np.round(np.asarray(T), 12).tobytes())
    h.update("".join(contents.static_xml).encode() + str(contents.target).encode())
    return h.hexdigest()[:16]


def test_dishwasher_default_racks_unchanged_by_the_kinds_option():
    """The ``kinds`` option leaves the default racks as they were built before it existed (hashes taken then)."""
    expected = ["3b1e69a5ab9ae443", "f640ad4ebe56dfe3", "cb0b4f5724c8b4a9"]
    assert [_dishwasher_fingerprint(s) for s in (1, 2, 3)] == expected
    assert _dishwasher_fingerprint(2, kinds=("plate", "bowl", "mug")) == "f640ad4ebe56dfe3"


def test_dishwasher_kinds_option_draws_only_those_items(katana):
    from sim.errors import SceneError

    for seed in (2_070_000, 2_070_001, 2_070_002):
        scene = make_scene("dishwasher", katana, seed=seed, kinds=("plate", "bowl"))
        assert {o.spec.object_class for o in scene.objects} <= {"plate", "bowl"}
        assert scene.objects[scene.target].spec.object_class == "plate"
    with pytest.raises(SceneError):
        make_scene("dishwasher", katana, seed=1, kinds=("plate", "cup"))


def test_dishwasher_stands_the_robot_on_a_higher_mount(katana):
    """The rack's robot stands ``mount_raise_m`` higher than on the table scenes (default MOUNT_RAISE_M); 0 gives
    the table scenes' base; a negative or non-numeric raise is refused, naming the option."""
    from sim.errors import SceneError
    from sim.layout import layout_for
    from sim.scene import scene_kind
    from sim.scene_kinds.dishwasher import MOUNT_RAISE_M

    table_z = layout_for(katana).transform_base_to_world[2, 3]
    kind = scene_kind("dishwasher")
    assert kind.place(layout_for(katana)).transform_base_to_world[2, 3] == pytest.approx(table_z + MOUNT_RAISE_M)
    assert kind.place(layout_for(katana), mount_raise_m=0.0).transform_base_to_world[2, 3] == pytest.approx(table_z)
    scene = make_scene("dishwasher", katana, seed=1, mount_raise_m=0.05)
    assert scene.robot.transform_base_to_world[2, 3] == pytest.approx(table_z + 0.05)
    for bad in (-0.1, "high", True):
        with pytest.raises(SceneError, match="mount_raise_m"):
            kind.place(layout_for(katana), mount_raise_m=bad)


def test_the_kitchen_pool_option_draws_the_neighbours_from_it_and_is_checked(katana):
    scene = make_scene("clutter_kitchen", katana, 2_060_000, pool=("plate", "bowl", "block"))
    assert {o.spec.object_class for o in scene.objects} <= {"plate", "bowl", "block"}
    default = [o.spec.object_class for o in make_scene("clutter_kitchen", katana, 4).objects]
    assert default == [o.spec.object_class for o in make_scene("clutter_kitchen", katana, 4, pool=None).objects]
    with pytest.raises(SceneError, match="pool"):
        make_scene("clutter_kitchen", katana, 1, pool=("helmet",))


def test_the_terrain_targets_and_pool_options_draw_from_them_and_are_checked(katana):
    scene = make_scene("clutter_terrain", katana, 2_050_000, targets=("block", "bowl"), pool=("plate", "bowl", "block"))
    classes = [o.spec.object_class for o in scene.objects]
    assert classes[0] in ("block", "bowl") and set(classes[1:]) <= {"plate", "bowl", "block"}
    default = [o.spec.object_class for o in make_scene("clutter_terrain", katana, 4).objects]
    assert default == [o.spec.object_class for o in make_scene("clutter_terrain", katana, 4, targets=None).objects]
    assert default[0] in ("cardboard_tube", "rock")
    with pytest.raises(SceneError, match="targets"):
        make_scene("clutter_terrain", katana, 1, targets=("unicorn",))
    with pytest.raises(SceneError, match="pool"):
        make_scene("clutter_terrain", katana, 1, pool=())


def test_the_kitchen_extras_option_draws_ready_objects_beside_the_pool_and_is_checked(katana):
    """``extras``: ready object specs (here a rock standing in for a loaded mesh) drawn alongside the pool's
    classes, each a copy named as the scene's objects are; none given, the scene is the pool's alone."""
    extra = make_object("rock", 7, name="anything")
    pool = ("plate", "bowl", "block")
    scene = make_scene("clutter_kitchen", katana, 2_060_000, pool=pool, extras=(extra,))
    classes = [o.spec.object_class for o in scene.objects]
    assert "rock" in classes[1:] and set(classes[1:]) <= {*pool, "rock"}
    names = [o.spec.name for o in scene.objects]
    assert names == [f"object_{i}" for i in range(len(names))]
    plain = make_scene("clutter_kitchen", katana, 2_060_000, pool=pool, extras=())
    assert [o.spec.object_class for o in plain.objects] == [
        o.spec.object_class for o in make_scene("clutter_kitchen", katana, 2_060_000, pool=pool).objects
    ]
    with pytest.raises(SceneError, match="extras"):
        make_scene("clutter_kitchen", katana, 1, extras=("mug",))
