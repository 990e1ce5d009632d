"""Kinematics speed per robot: FK (all frames), collision against a 25,000-point cloud + table, IK, CasADi FK.

    python -m benchmarks.kinematics_speed --out results/kinematics_speed.json

Targets on the 2-core reference machine: collision_cloud_us <= 200, ik_ms <= 3 with ik_success_rate >= 0.95,
casadi_fk_batch_us <= 5. The cloud is synthetic (points on a table top and on four boxes in front of the
robot, with 2 mm noise), the configurations put the hand 5-15 cm above cloud points, pointing down: the
situation of the sampler's clearance check.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from benchmarks._common import environment, median_us, write_json
from kinematics import CollisionChecker, load_robot, solve_ik
from kinematics.casadi_fk import casadi_kinematics
from robots import robot_names

BASES = {"wam_barrett": [-0.65, 0.0, -0.2], "katana_gripper": [-0.35, 0.0, 0.0]}


def synthetic_cloud(rng: np.random.Generator, n: int, centre_x: float) -> np.ndarray:
    """``n`` points (world, m): 60% on a 0.6 x 0.6 m table patch at z=0, 40% on the tops/sides of 4 boxes."""
    n_table = int(0.6 * n)
    table = np.c_[rng.uniform(-0.3, 0.3, (n_table, 2)) + [centre_x, 0.0], np.zeros(n_table)]
    boxes = []
    per = (n - n_table) // 4
    for _ in range(4):
        c = np.r_[rng.uniform(-0.2, 0.2, 2) + [centre_x, 0.0], 0.0]
        h = rng.uniform(0.02, 0.06, 3)
        face = rng.integers(0, 3, per)
        p = rng.uniform(-1, 1, (per, 3)) * h
        p[face == 0, 2] = h[2]
        p[face == 1, 0] = h[0] * np.sign(p[face == 1, 0])
        p[face == 2, 1] = h[1] * np.sign(p[face == 2, 1])
        boxes.append(c + [0, 0, h[2]] + p)
    pts = np.vstack([table, *boxes])
    pts = np.vstack([pts, table[: n - len(pts)]])
    return pts + rng.normal(scale=0.002, size=pts.shape)


def top_down_pose(point: np.ndarray, height: float, yaw: float) -> np.ndarray:
    """Hand pose above ``point`` with the approach axis (x) pointing down and closing axis turned by yaw."""
    T = np.eye(4)
    a = np.array([0.0, 0.0, -1.0])
    c = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    T[:3, :3] = np.c_[a, c, np.cross(a, c)]
    T[:3, 3] = point + [0, 0, height]
    return T


def bench_robot(name: str, n_cloud: int, repeats: int, seed: int) -> dict:
    robot = load_robot(name)
    base = np.eye(4)
    base[:3, 3] = BASES[name]
    robot.set_base(base)
    rng = np.random.default_rng(seed)
    out: dict = {"dof": robot.dof}

    thetas = robot.random_theta(rng, repeats)
    it = iter(np.tile(thetas, (3, 1)))
    out["fk_us"] = median_us(lambda: robot.forward_kinematics(next(it)), repeats)

    # IK on reachable random targets (FK of random configurations), from home with seeded restarts.
    ik_times, ik_ok = [], []
    for k in range(repeats):
        theta = robot.random_theta(rng)
        theta[robot.n_arm :] = 0.0
        target = robot.hand_pose(theta)
        t0 = time.perf_counter()
        res = solve_ik(robot, target, seed=k)
        ik_times.append(time.perf_counter() - t0)
        ik_ok.append(res.success)
    out["ik_ms"] = float(np.median(ik_times) * 1e3)
    out["ik_success_rate"] = float(np.mean(ik_ok))

    # Collision: whole robot (fingers excluded, 1 cm margin) vs a 25k-point octree (1 cm voxels) + the table.
    centre_x = BASES[name][0] + (0.6 if name == "wam_barrett" else 0.3)
    cloud = synthetic_cloud(rng, n_cloud, centre_x)
    cc = CollisionChecker(robot, margin=0.01, include_fingers=False)
    cc.add_point_cloud("cloud", cloud, resolution=0.01)
    T_table = np.eye(4)
    T_table[:3, 3] = [centre_x, 0.0, -0.02]
    cc.add_box("table", [0.4, 0.5, 0.02], T_table)
    configs = []
    while len(configs) < repeats:
        p = cloud[rng.integers(len(cloud))]
        res = solve_ik(robot, top_down_pose(p, rng.uniform(0.05, 0.15), rng.uniform(-np.pi, np.pi)), seed=len(configs))
        if res.success:
            configs.append(res.theta)
    it = iter(configs * 3)
    out["collision_cloud_us"] = median_us(lambda: cc.check(next(it)), repeats)
    out["collision_fraction_in_collision"] = float(np.mean([cc.check(c).in_collision for c in configs]))

    # CasADi FK of every body frame, batched over 1000 configurations (SX virtual machine, map).
    ck = casadi_kinematics(robot)
    n_batch = 1000
    F = ck.all_frames.map(n_batch, "serial")
    TH = robot.random_theta(rng, n_batch).T
    out["casadi_fk_batch_us"] = median_us(lambda: F(TH), 20) / n_batch
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="results/kinematics_speed.json")
    p.add_argument("--repeats", type=int, default=200)
    p.add_argument("--cloud-points", type=int, default=25000)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    targets = {"collision_cloud_us": 200.0, "ik_ms": 3.0, "ik_success_rate": 0.95, "casadi_fk_batch_us": 5.0}
    robots_out = {}
    for name in robot_names():
        print(f"[kinematics_speed] {name} ...", flush=True)
        robots_out[name] = bench_robot(name, args.cloud_points, args.repeats, args.seed)
    payload = {
        "benchmark": "kinematics_speed",
        "config": vars(args),
        "targets": targets,
        "robots": robots_out,
        **environment(),
    }
    write_json(payload, args.out)
    print(json.dumps(robots_out, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
