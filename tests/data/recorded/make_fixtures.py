"""Write the recorded observations of tests/data/recorded/ (the README there says what each is).

Each is a simulated scene observed by the simulated depth and RGB cameras, with the ground-truth target mask,
its depth rounded to whole millimetres (what a 16-bit millimetre sensor file holds) and written with
:meth:`grasp_opt.Observation.save`; ``recorded.json`` holds, per observation, how it was made and the pose of
the robot's base in that scene (the planner needs it). Run from the repository root, with the sim extra:

    python tests/data/recorded/make_fixtures.py
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from grasp_opt import Observation
from sim import make_scene

HERE = Path(__file__).resolve().parent

#: name -> (robot, scene kind, seed, object class of a single-object scene or None)
FIXTURES = {
    "katana_single_block_2": ("katana_gripper", "single", 2, "block"),
    "katana_single_box_80001": ("katana_gripper", "single", 80001, "box"),
    "wam_single_block_3": ("wam_barrett", "single", 3, "block"),
    "wam_clutter_kitchen_2": ("wam_barrett", "clutter_kitchen", 2, None),
}


def record(robot: str, kind: str, seed: int, object_class: str | None) -> tuple[Observation, dict]:
    """The observation of one scene (millimetre depth, the true target mask) and its entry in the index."""
    options = {} if object_class is None else {"object_class": object_class}
    scene = make_scene(kind, robot, seed=seed, **options)
    obs, truth = scene.observe()
    rounded = Observation.from_depth(
        np.round(obs.depth, 3),
        obs.K,
        obs.transform_camera_to_world,
        rgb=obs.rgb,
        mask=obs.mask,
        rgb_K=obs.rgb_K,
        transform_rgb_camera_to_world=obs.transform_rgb_camera_to_world,
    )
    target = truth.objects[truth.target]
    entry = {
        "robot": robot,
        "scene": kind,
        "seed": seed,
        "object_class": object_class,
        "target_class": target.object_class,
        "objects": len(truth.objects),
        "target_pixels": int(rounded.mask.sum()),
        "transform_base_to_world": scene.robot.transform_base_to_world.tolist(),
    }
    return rounded, entry


def main() -> None:
    index = {}
    for name, spec in FIXTURES.items():
        obs, entry = record(*spec)
        path = obs.save(HERE / f"{name}.npz")
        index[name] = entry
        size = path.stat().st_size / 1000
        print(f"{path.name}: {size:.0f} kB, {obs.n_points} points, target {entry['target_class']}")
    (HERE / "recorded.json").write_text(json.dumps(index, indent=1) + "\n")


if __name__ == "__main__":
    main()
