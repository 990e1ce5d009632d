"""Simulation speed per robot: a depth frame, an RGB frame, a floating-hand trial, an arm trial.

    python -m benchmarks.sim_speed --out results/sim_speed.json

Wall times on one core (the process is pinned to one CPU when the OS allows). Targets on the 2-core
reference machine: depth_frame_ms <= 10, rgb_frame_ms <= 30, floating_trial_s <= 0.3, arm_trial_s <= 1.0.
The trials are the scripted top-down block grasps of the harness tests (a full grasp, close, lift, hold);
``*_trial_s`` is the median over repeated trials on a scene whose MuJoCo model is compiled (cached per scene
and mode), ``*_first_trial_s`` the first trial, compile included.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from benchmarks._common import environment, write_json
from kinematics import load_robot
from robots import robot_names

HEIGHT = {"wam_barrett": 0.0, "katana_gripper": 0.01}  # hand centre above the block centre (tests/test_harness.py)


def bench(name: str, repeats: int, trials: int) -> dict:
    import sim  # noqa: F401  (sets MUJOCO_GL)
    from sim.harness import run_trial
    from sim.render import render_rgb
    from sim.scene import make_scene
    from sim.scripted import top_down_plan
    from sim.sensors import capture_depth

    robot = load_robot(name)
    scene = make_scene("clutter_kitchen", robot, seed=0)
    model, data = scene.model("arm"), scene.initial_data("arm")
    rng = np.random.default_rng(0)
    out = {}
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        capture_depth(model, data, scene.depth_config, scene.transform_camera_to_world, rng)
        times.append(time.perf_counter() - t0)
    out["depth_frame_ms"] = float(np.median(times) * 1e3)
    render_rgb(model, data, "rgb_camera", scene.rgb_config.width, scene.rgb_config.height)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        render_rgb(model, data, "rgb_camera", scene.rgb_config.width, scene.rgb_config.height)
        times.append(time.perf_counter() - t0)
    out["rgb_frame_ms"] = float(np.median(times) * 1e3)
    block = make_scene("single", robot, seed=3, object_class="block")
    plan = top_down_plan(block, HEIGHT[name])
    for mode in ("floating", "arm"):
        first = run_trial(block, plan, mode=mode)  # includes compiling this mode's MuJoCo model
        out[f"{mode}_first_trial_s"] = first.wall_time
        walls, ok = [], []
        for _ in range(trials):
            o = run_trial(block, plan, mode=mode)
            walls.append(o.wall_time)
            ok.append(o.success)
        out[f"{mode}_trial_s"] = float(np.median(walls))
        out[f"{mode}_trial_success"] = float(np.mean(ok))
        out[f"{mode}_sim_time_s"] = o.sim_time
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="results/sim_speed.json")
    p.add_argument("--repeats", type=int, default=30)
    p.add_argument("--trials", type=int, default=5)
    args = p.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    targets = {"depth_frame_ms": 10.0, "rgb_frame_ms": 30.0, "floating_trial_s": 0.3, "arm_trial_s": 1.0}
    res = {}
    for name in robot_names():
        print(f"[sim_speed] {name} ...", flush=True)
        res[name] = bench(name, args.repeats, args.trials)
    write_json(
        {"benchmark": "sim_speed", "config": vars(args), "targets": targets, "robots": res, **environment()}, args.out
    )
    print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
