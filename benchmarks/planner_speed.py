"""Planner speed: the features of 1,000 configurations, and whole plans on clutter scenes, per stage.

    python -m benchmarks.planner_speed --out results/planner_speed.json
    python -m benchmarks.planner_speed --approach --out results/approach_speed.json   # approach planning only
    python -m benchmarks.planner_speed --scaling --out results/planner_scaling.json   # growth + refinement

``--scaling`` (:func:`scaling_speed`, :func:`candidates_speed`, :func:`refinement_speed`): how the cloud
index and the features grow with the cloud size N and the number of configurations M (synthetic clouds), how
each plan stage grows with the number of candidate hand centres (clutter_kitchen, wam_barrett), and the time
of one refinement solve and of one IPOPT iteration (``paper_refined`` on single-object scenes); a table on
stdout and a log-log chart ``<out>.png``. Times are wall clock and CPU time of this process (the machine is
shared: CPU time is the steadier of the two).

Targets on the 2-core reference machine: features_1000_ms <= 20 (1,000 configurations on a 25,000-point
cloud); for wam_barrett, plan_s_median <= 1.0 and plan_s_p95 <= 2.0 (clutter_kitchen scenes, the shipped
models, the default budget, ``plan()``'s default method with its refinement unless ``--method``). Approach
planning (``--approach``, :func:`approach_speed`): 0.1 s median
where the straight joint segment from home is blocked (clutter_terrain and clutter_kitchen).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from benchmarks._common import environment, write_json
from benchmarks.kinematics_speed import synthetic_cloud
from robots import robot_names


def features_speed(repeats: int) -> dict:
    from scipy.spatial.transform import Rotation

    from grasp_opt.perception.cloud import CloudIndex
    from grasp_opt.score.features import HandGeometry, compute_features
    from kinematics import load_robot

    robot = load_robot("wam_barrett")
    hand = HandGeometry.from_robot(robot)
    rng = np.random.default_rng(0)
    cloud = synthetic_cloud(rng, 25000, 0.0)
    t0 = time.perf_counter()
    index = CloudIndex(cloud)
    index_ms = (time.perf_counter() - t0) * 1e3
    M = 1000
    c = cloud[rng.integers(len(cloud), size=M)]
    R = Rotation.random(M, random_state=1).as_matrix()
    dirs = np.stack([R[:, :, 1], R[:, :, 2]], 1)
    compute_features(index, c, R, dirs, hand)
    times, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        compute_features(index, c, R, dirs, hand)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return {
        "features_1000_ms": float(np.median(times) * 1e3),
        "features_1000_cpu_ms": float(np.median(cpu) * 1e3),
        "cloud_index_ms": index_ms,
        "cloud_points": 25000,
    }


def _timed(fn, repeats: int) -> tuple[float, float]:
    """Median wall and CPU milliseconds of ``fn()`` over ``repeats`` calls (after one warm-up call)."""
    fn()
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return float(np.median(wall) * 1e3), float(np.median(cpu) * 1e3)


def scaling_speed(repeats: int, sizes=(5000, 10000, 25000, 50000), counts=(100, 300, 1000, 3000)) -> list[dict]:
    """Cloud index and features time against the cloud size N and the number of configurations M."""
    from scipy.spatial.transform import Rotation

    from grasp_opt.perception.cloud import CloudIndex
    from grasp_opt.score.features import HandGeometry, compute_features
    from kinematics import load_robot

    hand = HandGeometry.from_robot(load_robot("wam_barrett"))
    rows = []
    for N in sizes:
        rng = np.random.default_rng(0)
        cloud = synthetic_cloud(rng, N, 0.0)
        index_ms, index_cpu = _timed(lambda cloud=cloud: CloudIndex(cloud), max(1, repeats // 3))
        index = CloudIndex(cloud)
        for M in counts:
            c = cloud[rng.integers(len(cloud), size=M)]
            R = Rotation.random(M, random_state=1).as_matrix()
            dirs = np.stack([R[:, :, 1], R[:, :, 2]], 1)
            ms, cpu = _timed(lambda c=c, R=R, d=dirs, ix=index: compute_features(ix, c, R, d, hand), repeats)
            rows.append(
                {
                    "cloud_points": N,
                    "configurations": M,
                    "features_ms": ms,
                    "features_cpu_ms": cpu,
                    "cloud_index_ms": index_ms,
                    "cloud_index_cpu_ms": index_cpu,
                }
            )
            print(
                f"[planner_speed] N={N} M={M}: features {ms:.1f} ms (cpu {cpu:.1f}), index {index_ms:.1f} ms",
                flush=True,
            )
    return rows


def candidates_speed(scenes: int, counts=(3, 6, 12, 24), robot_name: str = "wam_barrett") -> list[dict]:
    """Median stage times of whole plans against the number of candidate hand centres (default budget)."""
    from grasp_opt import GraspPlanner, PlannerConfig
    from kinematics import load_robot
    from sim.scene import make_scene

    robot = load_robot(robot_name)
    obs = []
    for s in range(scenes):
        scene = make_scene("clutter_kitchen", robot, seed=100 + s)
        obs.append((scene.robot, scene.observe()[0]))
    rows = []
    for k in counts:
        stages: dict[str, list[float]] = {}
        totals = []
        for s, (r, o) in enumerate(obs):
            planner = GraspPlanner(r, config=PlannerConfig(n_candidates=k))
            t0 = time.perf_counter()
            res = planner.plan(o, seed=s)
            totals.append(time.perf_counter() - t0)
            for name, v in res.timings.items():
                stages.setdefault(name, []).append(v)
        row = {"candidates": k, "plan_s_median": float(np.median(totals)),
               **{f"{n}_s": float(np.median(v)) for n, v in stages.items()}}  # fmt: skip
        rows.append(row)
        print(f"[planner_speed] {k} candidates: plan {row['plan_s_median']:.3f} s", flush=True)
    return rows


def refinement_speed(scenes: int, names: list[str] | None = None) -> dict:
    """One refinement solve and one IPOPT iteration (medians over the seeds of ``paper_refined`` plans)."""
    from grasp_opt import GraspPlanner
    from grasp_opt.refine import RefinedSampling, refinement_problem
    from kinematics import load_robot
    from sim.scene import make_scene

    out = {}
    for name in names or robot_names():
        robot = load_robot(name)
        t0 = time.perf_counter()
        problem = refinement_problem(robot)
        build_s = time.perf_counter() - t0
        solves, per_iter, iters, statuses = [], [], [], {}
        for s in range(scenes):
            cls = ("box", "ball", "apple", "cd_container")[s % 4]
            scene = make_scene("single", robot, seed=300 + s, object_class=cls)
            obs, _ = scene.observe()
            scored = GraspPlanner(scene.robot).score(obs, seed=s, method=RefinedSampling(n_seeds=3))
            for e in scored.diagnostics.get("refinement", []):
                if "iterations" not in e:
                    continue
                solves.append(e["time_s"])
                iters.append(e["iterations"])
                per_iter.append(e["time_s"] / max(e["iterations"], 1))
                statuses[e["decision"]] = statuses.get(e["decision"], 0) + 1
        out[name] = {"problem_build_s": build_s, "solves": len(solves),
                     "solve_ms_median": float(np.median(solves) * 1e3) if solves else None,
                     "iteration_ms_median": float(np.median(per_iter) * 1e3) if per_iter else None,
                     "iterations_median": float(np.median(iters)) if iters else None,
                     "decisions": statuses, "n_variables": problem.n_z, "n_constraints": len(problem.lbg)}  # fmt: skip
        print(f"[planner_speed] refinement {name}: {out[name]}", flush=True)
    return out


def scaling_chart(res: dict, out) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    rows = res["features_scaling"]
    for N in sorted({r["cloud_points"] for r in rows}):
        rs = [r for r in rows if r["cloud_points"] == N]
        ax.plot([r["configurations"] for r in rs], [r["features_cpu_ms"] for r in rs], "o-", label=f"N = {N}")
    ax.set(
        xscale="log",
        yscale="log",
        xlabel="configurations M",
        ylabel="features CPU time (ms)",
        title="features against M and the cloud size N",
    )
    ax.legend(fontsize=8)
    crow = res["candidates_scaling"]
    for stage in ("preprocess", "candidates", "sampling", "features", "score", "planning"):
        ys = [r.get(f"{stage}_s", np.nan) for r in crow]
        bx.plot([r["candidates"] for r in crow], np.maximum(ys, 1e-5), "o-", label=stage)
    bx.set(
        xscale="log",
        yscale="log",
        xlabel="candidate hand centres",
        ylabel="stage time (s, median)",
        title="plan stages against the candidates (wam_barrett)",
    )
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def print_tables(res: dict) -> None:
    print("| N points | M configs | features ms (cpu) | index ms (cpu) |\n|---|---|---|---|")
    for r in res["features_scaling"]:
        print(
            f"| {r['cloud_points']} | {r['configurations']} | {r['features_ms']:.1f} ({r['features_cpu_ms']:.1f}) "
            f"| {r['cloud_index_ms']:.1f} ({r['cloud_index_cpu_ms']:.1f}) |"
        )
    stages = [k for k in res["candidates_scaling"][0] if k.endswith("_s")]
    print("\n| candidates | plan s | " + " | ".join(stages) + " |\n|" + "---|" * (len(stages) + 2))
    for r in res["candidates_scaling"]:
        print(
            f"| {r['candidates']} | {r['plan_s_median']:.3f} | "
            + " | ".join(f"{r.get(k, 0):.4f}" for k in stages)
            + " |"
        )


def plan_speed(robot_name: str, scenes: int, model=None, method: str | None = None) -> dict:
    """Whole plans (``method``; None: :data:`grasp_opt.planner.DEFAULT_METHOD`, as ``plan()`` plans) on ``scenes``
    clutter_kitchen scenes: the median, 95th percentile and largest wall time (s), the stages' medians."""
    from grasp_opt.planner import DEFAULT_METHOD
    from kinematics import load_robot
    from sim.episode import Episode

    method = method or DEFAULT_METHOD
    robot = load_robot(robot_name)
    totals, stages, ok = [], {}, []
    for seed in range(scenes):
        ep = Episode.start(robot, "clutter_kitchen", seed=100 + seed)
        ep.planner(model=model)  # load the model outside the timing
        res = ep.plan(seed=seed, method=method)
        totals.append(ep.timings["plan"])
        ok.append(res.ok)
        for k, v in res.timings.items():
            stages.setdefault(k, []).append(v)
    return {
        "method": method,
        "plan_s_median": float(np.median(totals)),
        "plan_s_p95": float(np.percentile(totals, 95)),
        "plan_s_max": float(np.max(totals)),
        "stage_s_median": {k: float(np.median(v)) for k, v in stages.items()},
        "grasp_found_rate": float(np.mean(ok)),
        "scenes": scenes,
    }


def _approach_stats(diags) -> dict:
    """Time (s) median/p90 and outcome counts of approach queries (:class:`grasp_opt.approach.ApproachDiagnostics`)."""
    t = np.array([d.time_s for d in diags])
    lengths = np.array([d.path_length_rad for d in diags if d.ok])
    out = {
        "queries": len(diags),
        "status": {s: sum(d.status == s for d in diags) for s in sorted({d.status for d in diags})},
    }
    if len(t):
        out.update(
            time_s_median=float(np.median(t)),
            time_s_p90=float(np.percentile(t, 90)),
            time_s_max=float(t.max()),
            path_found_rate=float(np.mean([d.ok for d in diags])),
        )
    if len(lengths):
        out["path_length_rad_median"] = float(np.median(lengths))
    return out


def approach_speed(robot_name: str, scenes: int, kinds=("clutter_terrain", "clutter_kitchen"), pairs: int = 6) -> dict:
    """Approach planning in clutter: for each scene, every approach query the planner makes for its best
    grasps (``PlannerConfig.max_plan_attempts``, from the robot's home to each pre-grasp IK found), with the
    configured planner (``rrt_connect``: the straight segment first). Reported over the queries whose start
    and goal are valid: the time median / p90, the fraction where the straight segment was blocked, and the
    time where it was. ``random_starts``: a harder set where the straight segment is blocked more often:
    from ``pairs`` random collision-free arm configurations (uniform in the joint limits) to the pre-grasps
    found, in the same scenes (a robot re-planning from wherever it stands)."""
    from grasp_opt.approach import ApproachProblem, JointSpaceValidity, get_approach_planner
    from kinematics import load_robot
    from sim.episode import Episode

    robot = load_robot(robot_name)
    per_kind = {}
    every, random_starts = [], []
    for kind in kinds:
        diags = []
        for seed in range(scenes):
            ep = Episode.start(robot, kind, seed=300 + seed)
            planner = ep.planner()
            scored = ep.score(seed=seed, method="paper")
            pres = []
            for rank, s in enumerate(scored.order()[: planner.config.max_plan_attempts]):
                plan = planner.plan_path(scored, scored.theta[s], seed + rank, diags)
                if plan is not None:
                    pres.append(plan.theta_pregrasp)
            n, cfg, r = robot.n_arm, planner.config, ep.scene.robot
            impl = get_approach_planner(cfg.approach_planner)
            rng = np.random.default_rng(seed)
            for k in range(pairs if pres else 0):  # a random collision-free start to one of the pre-grasps
                goal = pres[k % len(pres)]
                v = JointSpaceValidity(scored.context.path_checker, goal[n:])
                start = next(q for q in rng.uniform(r.limits.lower[:n], r.limits.upper[:n], (1000, n)) if v(q))
                problem = ApproachProblem(
                    start,
                    goal[:n],
                    r.limits.lower[:n],
                    r.limits.upper[:n],
                    v,
                    cfg.approach_resolution,
                    cfg.approach_max_checks,
                    1000 * seed + k,
                    cfg.path_checks,
                )
                random_starts.append(impl.solve(problem).diagnostics)
            print(f"[planner_speed] approach {robot_name} {kind} seed {300 + seed}: {len(diags)} queries", flush=True)
        every += diags
        per_kind[kind] = _approach_report(diags)
    return {
        "planner": planner.config.approach_planner,
        "scenes_per_kind": scenes,
        "from_home": _approach_report(every),
        "by_kind": per_kind,
        "random_starts": _approach_report(random_starts),
    }


def _approach_report(diags) -> dict:
    tested = [d for d in diags if d.straight_blocked is not None]
    blocked = [d for d in tested if d.straight_blocked]
    fraction = float(np.mean([d.straight_blocked for d in tested])) if tested else float("nan")
    return {
        "all": _approach_stats(diags),
        "valid_endpoints": _approach_stats(tested),
        "straight_blocked_fraction": fraction,
        "where_blocked": _approach_stats(blocked),
    }


def _models(specs: list[str], parser: argparse.ArgumentParser) -> dict:
    """``--model`` values -> robot name (``*`` for every robot) -> model ('heuristic' or a path)."""
    out = {}
    for spec in specs:
        if spec == "heuristic":
            out["*"] = "heuristic"
        elif "=" in spec:
            name, path = spec.split("=", 1)
            out[name] = path
        else:
            parser.error(f"--model takes 'heuristic' or ROBOT=PATH (a model is for one robot); got {spec!r}")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="results/planner_speed.json")
    p.add_argument("--scenes", type=int, default=8)
    p.add_argument("--repeats", type=int, default=10)
    p.add_argument(
        "--model",
        default=None,
        help="'heuristic' (the heuristic score for both robots) or ROBOT=PATH to a "
        "model JSON, repeatable (default: the shipped models)",
        action="append",
    )
    p.add_argument("--method", default=None, help="the plans' method (default: plan()'s default method)")
    p.add_argument("--approach", action="store_true", help="approach planning in clutter only (approach_speed)")
    p.add_argument("--scaling", action="store_true", help="stage growth with N, M, candidates; refinement solves")
    args = p.parse_args(argv)
    if args.scaling:
        from pathlib import Path

        res = {"features_scaling": scaling_speed(args.repeats), "candidates_scaling": candidates_speed(args.scenes),
               "refinement": refinement_speed(args.scenes)}  # fmt: skip
        write_json(
            {"benchmark": "planner_speed.scaling", "config": vars(args), "results": res, **environment()}, args.out
        )
        scaling_chart(res, Path(args.out).with_suffix(".png"))
        print_tables(res)
        print(json.dumps(res["refinement"], indent=2))
        return 0
    if args.approach:
        res = {name: approach_speed(name, args.scenes) for name in robot_names()}
        targets = {"wam_barrett.from_home.where_blocked.time_s_median": 0.1}
        write_json(
            {
                "benchmark": "planner_speed.approach",
                "config": vars(args),
                "targets": targets,
                "results": res,
                **environment(),
            },
            args.out,
        )
        print(json.dumps(res, indent=2))
        return 0
    print("[planner_speed] features ...", flush=True)
    res = {"features": features_speed(args.repeats)}
    models = _models(args.model or [], p)
    for name in robot_names():
        print(f"[planner_speed] plans with {name} ...", flush=True)
        res[name] = plan_speed(name, args.scenes, models.get(name, models.get("*")), args.method)
    targets = {"features_1000_ms": 20.0, "wam_barrett.plan_s_median": 1.0, "wam_barrett.plan_s_p95": 2.0}
    write_json(
        {"benchmark": "planner_speed", "config": vars(args), "targets": targets, "results": res, **environment()},
        args.out,
    )
    print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
