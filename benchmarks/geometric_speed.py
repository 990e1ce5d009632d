"""``geometric``'s plan time on the validation split: per stage, median and 90th percentile, planning only.

    python -m benchmarks.geometric_speed --out results/geometric_speed.json
    python -m benchmarks.geometric_speed --robots wam_barrett,katana_gripper --per-class 4 --poses 1

Scenes (the validation split only, :mod:`benchmarks.splits`; never the test classes): ``--per-class`` held-out
``single`` scenes of each training class (:func:`benchmarks.splits.validation_scene_seeds`, the seeds of
``benchmarks.table1 --split validation``) and ``--poses`` poses of each of the 16 validation meshes placed as
single-object scenes (the seeds ``benchmarks.table1 --split validation`` gives them). Per scene: the episode's
observation with the planner's segmenter's mask, then ``GraspPlanner(robot).plan(obs, seed, method="geometric")``
with the default configuration, timed alone (the planner is made, and its model loaded, before the clock starts;
nothing is executed). Recorded per plan: the wall and CPU time of the whole plan, the planner's stage timings
(``GraspResult.timings``), the status, the fallback, the section counts and the chosen configuration ``theta``
(rad), so that two runs (two commits) can be compared scene by scene (:func:`compare`; ``--compare OTHER.json``
prints the ratio of the medians and whether every chosen ``theta`` is the same). Summaries per robot and per
group (``scenes``: the training classes; ``meshes``: the validation meshes): median and 90th percentile of the
plan and of each stage. The times are wall clock on whatever machine runs it: compare runs made on the same
machine back to back, never across machines.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, provenance, write_json

TARGETS = {"plan_s_median": 1.0, "plan_s_p90": 2.0}


def scenes(per_class: int, poses: int, meshes: int | None = None) -> list[tuple[str, str | None, object, int]]:
    """``(group, class, validation mesh spec, seed)`` of the validation split: ``per_class`` held-out scenes of
    each training class, ``poses`` poses of each of the first ``meshes`` validation meshes (all by default)."""
    from benchmarks.splits import VALIDATION_MESHES, validation_dir, validation_scene_seeds
    from sim.mesh_objects import load_mesh_object
    from sim.objects import TRAINING_CLASSES

    out = [("scenes", c, None, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, per_class)]
    folder = validation_dir()
    if poses > 0 and not folder.is_dir():
        raise SystemExit(f"no validation meshes at {folder}; set GRASP_OPT_VALIDATION to their folder")
    for i, vm in enumerate(VALIDATION_MESHES[:meshes] if poses > 0 else ()):
        spec = load_mesh_object(folder / vm.file, mass=vm.mass_kg)
        base = validation_scene_seeds(TRAINING_CLASSES[0], 1, 100 + 10 * i)[0]  # as benchmarks.table1 seeds them
        out += [("meshes", None, spec, base + t) for t in range(poses)]
    return out


def plan_row(robot_name: str, group: str, cls: str | None, mesh, seed: int) -> dict:
    """One timed ``geometric`` plan of one validation scene (the planner is made before the clock starts)."""
    from grasp_opt import GraspPlanner
    from sim.episode import Episode

    ep = Episode.start(robot_name, "single", seed, object_class=cls, mesh_object=mesh, target="segmented")
    planner = GraspPlanner(ep.scene.robot)  # the scene's robot, standing where the scene put it
    t0, c0 = time.perf_counter(), time.process_time()
    res = planner.plan(ep.observation, seed=seed, method="geometric")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sections = res.diagnostics.get("sections", {}) if res.diagnostics else {}
    return {
        "robot": robot_name,
        "group": group,
        "object": cls if mesh is None else mesh.object_class,
        "seed": int(seed),
        "plan_s": wall,
        "plan_cpu_s": cpu,
        "status": res.status,
        "fallback": res.fallback,
        "sections": {k: v for k, v in sections.items() if not isinstance(v, dict)},
        "timings": {k: float(v) for k, v in res.timings.items()},
        "theta": None if res.theta is None else [float(x) for x in res.theta],
    }


def _stats(values: list[float]) -> dict:
    v = np.asarray(values, dtype=float)
    if len(v) == 0:
        return {"n": 0}
    return {"n": len(v), "median": float(np.median(v)), "p90": float(np.percentile(v, 90)), "max": float(v.max())}


def summarise(rows: list[dict]) -> dict:
    """Per robot and group (and ``all``): the plan's and each stage's median / p90 (s), the statuses."""
    out: dict = {}
    for robot in sorted({r["robot"] for r in rows}):
        mine = [r for r in rows if r["robot"] == robot]
        out[robot] = {}
        for group in ("scenes", "meshes", "all"):
            sel = [r for r in mine if group == "all" or r["group"] == group]
            if not sel:
                continue
            stages = sorted({k for r in sel for k in r["timings"]})
            out[robot][group] = {
                "plan_s": _stats([r["plan_s"] for r in sel]),
                "plan_cpu_s": _stats([r["plan_cpu_s"] for r in sel]),
                "stages_s": {k: _stats([r["timings"].get(k, 0.0) for r in sel]) for k in stages},
                "ok": sum(r["status"] == "ok" for r in sel),
                "fallbacks": sum(bool(r["fallback"]) for r in sel),
            }
    return out


def compare(rows: list[dict], other: list[dict]) -> dict:
    """Scene by scene against another run's rows (same robot, object and seed): per robot and group the ratio of
    the median and of the 90th percentile plan times (other / these), and the scenes whose chosen ``theta``,
    status or fallback differs (``theta`` by more than 1e-9 rad)."""
    key = lambda r: (r["robot"], r["object"], r["seed"])  # noqa: E731
    theirs = {key(r): r for r in other}
    both = [(r, theirs[key(r)]) for r in rows if key(r) in theirs]
    differ = []
    for a, b in both:
        same = (a["theta"] is None) == (b["theta"] is None) and (
            a["theta"] is None or np.allclose(a["theta"], b["theta"], atol=1e-9, rtol=0.0)
        )
        if not same or a["status"] != b["status"] or a["fallback"] != b["fallback"]:
            differ.append(list(key(a)))
    out: dict = {"scenes": len(both), "theta_differs": differ}
    for robot in sorted({a["robot"] for a, _ in both}):
        out[robot] = {}
        for group in ("scenes", "meshes", "all"):
            sel = [(a, b) for a, b in both if a["robot"] == robot and (group == "all" or a["group"] == group)]
            if sel:
                mine, theirs_t = [a["plan_s"] for a, _ in sel], [b["plan_s"] for _, b in sel]
                out[robot][group] = {"median_s": float(np.median(mine)), "other_median_s": float(np.median(theirs_t)),
                                     "p90_s": float(np.percentile(mine, 90)),
                                     "other_p90_s": float(np.percentile(theirs_t, 90)),
                                     "median_ratio_other_over_this": float(np.median(theirs_t) / np.median(mine)),
                                     "p90_ratio_other_over_this": float(np.percentile(theirs_t, 90)
                                                                        / np.percentile(mine, 90))}  # fmt: skip
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robots", default="wam_barrett", help="comma-separated robots, in order (default %(default)s)")
    p.add_argument("--per-class", type=int, default=4, help="held-out scenes per training class (default %(default)s)")
    p.add_argument("--poses", type=int, default=1, help="poses per validation mesh, 0 for none (default %(default)s)")
    p.add_argument("--meshes", type=int, default=None, help="only the first N validation meshes (default: all 16)")
    p.add_argument("--out", default="results/geometric_speed.json")
    p.add_argument("--compare", default=None, help="another run's JSON: ratio of the medians and theta differences")
    args = p.parse_args(argv)
    if args.per_class < 0 or args.poses < 0 or (args.per_class == 0 and args.poses == 0):
        p.error("--per-class and --poses must be >= 0, not both 0")
    import sim  # noqa: F401  (registers the simulated objects)

    robots = args.robots.split(",")
    plan = scenes(args.per_class, args.poses, args.meshes)
    prov = provenance(
        "validation",
        0,
        [s for *_, s in plan],
        robots[0],
        None,
        "segmented",
        robots=robots,
        run=f"geometric_speed/{args.robots}",
    )
    rows = []
    for robot in robots:
        for k, (group, cls, mesh, seed) in enumerate(plan):
            row = plan_row(robot, group, cls, mesh, seed)
            rows.append(row)
            print(
                f"[geometric_speed] {robot} {k + 1}/{len(plan)} {row['object']} seed {seed}: {row['plan_s']:.2f} s "
                f"({row['status']}{', fallback ' + row['fallback'] if row['fallback'] else ''})",
                file=sys.stderr,
                flush=True,
            )
    payload = {
        "benchmark": "geometric_speed",
        "config": vars(args),
        "targets": TARGETS,
        "provenance": prov,
        "summary": summarise(rows),
        "rows": rows,
        **environment(),
    }
    if args.compare:
        payload["compare"] = {
            "other": args.compare,
            **compare(rows, json.loads(Path(args.compare).read_text())["rows"]),
        }
    write_json(payload, args.out)
    print(json.dumps({"summary": payload["summary"], "compare": payload.get("compare")}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
