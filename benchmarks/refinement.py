"""Refinement on the validation split, planning only: does each solve converge, in how many iterations, and
what does refinement add to the plan time (docs/math.md).

    python -m benchmarks.refinement --robot wam_barrett --per-class 4 --meshes 8 \\
        --out results/refinement_convergence_wam_barrett.json

Per scene (held-out training-class scenes, :func:`benchmarks.splits.validation_scene_seeds` at offset 500, and
one pose of each of the first ``--meshes`` validation meshes): the simulated sensors, the planner with the
shipped model, and in one process, on the same observation and planner seed, four plans:

- ``paper`` (sampling alone) and ``paper_refined`` (the same samples, the best ``--n-seeds`` refined);
- ``geometric`` (the rule alone) and ``geometric_refined`` (the same rule's grasps, the best refined).

Nothing is executed. Per solve: IPOPT's status, whether it converged (``Solve_Succeeded`` or
``Solved_To_Acceptable_Level``), its iterations, whether every finger ends within the contact tolerance of the
surface at closure and every opposition margin is met, the re-check's decision. Per plan: the plan time
(wall clock on a shared machine: compare the refined arm with its base arm of the same scene, as a ratio). The
JSON gives, per arm, the fraction of solves converged, the median iterations, the median and 95th percentile of
the plan time, and the per-scene ratio of refined to unrefined plan time; the targets are at least 80% of the
solves converged and, for the WAM, a refined plan time of at most 1.0 s median and 2.0 s p95. Rows go to
``<out>.trials.jsonl`` (key seed x object x arm): a rerun resumes. Progress goes to stderr. The benchmark is named
``refinement_convergence`` in its JSON: the equal-budget comparison of earlier versions (``refinement`` files in
results/, on the test split, with a wall-clock budget this refinement no longer has) is kept as it was.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, provenance, write_json

ARMS = ("paper", "paper_refined", "geometric", "geometric_refined")
BASE = {"paper_refined": "paper", "geometric_refined": "geometric"}
SEED_OFFSET = 500  # the class scenes' offset (the options were chosen on offset 0's scenes)
MESH_OFFSET = 800


def scenes(per_class: int, meshes: int) -> list[tuple[str | None, object, int]]:
    """``(class, validation mesh, seed)``: ``per_class`` held-out scenes of each training class and one pose of each
    of the first ``meshes`` validation meshes."""
    from benchmarks.splits import VALIDATION_MESHES, validation_scene_seeds
    from sim.objects import TRAINING_CLASSES

    out = [(c, None, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, per_class, offset=SEED_OFFSET)]
    for i, vm in enumerate(VALIDATION_MESHES[:meshes]):
        out += [(None, vm, s) for s in validation_scene_seeds(TRAINING_CLASSES[0], 1, offset=MESH_OFFSET + 10 * i)]
    return out


def method_for(arm: str, n_seeds: int, options):
    from grasp_opt.refine import RefinedGeometric, RefinedSampling

    if arm == "paper_refined":
        return RefinedSampling(n_seeds=n_seeds, options=options)
    if arm == "geometric_refined":
        return RefinedGeometric(n_seeds=n_seeds, options=options)
    return arm


def solve_row(e: dict, tol_m: float) -> dict:
    """One solve's report, reduced to what the summary needs."""
    contact = [abs(d) <= tol_m + 1e-4 for d in e["contact_m"] if d is not None]
    opposed = [o >= -1e-3 for o in e["opposition"] if o is not None]
    return {
        k: e[k]
        for k in (
            "status",
            "converged",
            "iterations",
            "time_s",
            "decision",
            "constraint_violation",
            "objective_seed",
            "objective",
            "score_seed",
            "score_refined",
        )
    } | {
        "contacts_met": bool(all(contact)),
        "opposition_met": bool(all(opposed)),
        "contact_m": e["contact_m"],
        "opposition": e["opposition"],
    }


def scene_rows(robot_name: str, cls, vm, seed: int, n_seeds: int, options) -> list[dict]:
    """The four arms' plans on one scene (see the module docstring)."""
    from benchmarks.splits import validation_dir
    from sim.episode import Episode
    from sim.mesh_objects import load_mesh_object

    mesh = None if vm is None else load_mesh_object(validation_dir() / vm.file, mass=vm.mass_kg, progress=None)
    ep = Episode.start(robot_name, "single", seed=seed, object_class=cls, mesh_object=mesh)
    planner = ep.planner()
    name = cls if vm is None else vm.name
    rows = []
    for arm in ARMS:
        t = time.perf_counter()
        res = planner.plan(ep.observation, seed, None, method_for(arm, n_seeds, options))
        plan_s = time.perf_counter() - t
        solves = [solve_row(e, options.contact_tolerance_m) for e in res.diagnostics.get("refinement", [])]
        rows.append(
            {
                "seed": seed,
                "object": name,
                "arm": arm,
                "ok": bool(res.ok),
                "plan_s": plan_s,
                "score": float(res.score) if res.ok else None,
                "fallback": res.fallback,
                "timings": dict(res.timings),
                "solves": solves,
            }
        )
    return rows


def _pct(v, q):
    return float(np.percentile(v, q)) if len(v) else None


def summarise(rows: list[dict]) -> dict:
    out = {}
    for arm in ARMS:
        rs = [r for r in rows if r["arm"] == arm]
        solves = [s for r in rs for s in r["solves"]]
        plan = [r["plan_s"] for r in rs]
        entry = {
            "plans": len(rs),
            "planned": sum(r["ok"] for r in rs),
            "plan_s_median": _pct(plan, 50),
            "plan_s_p95": _pct(plan, 95),
            "refinement_s_median": _pct([r["timings"].get("refinement", 0.0) for r in rs], 50),
        }
        if arm in BASE:
            base = {(r["seed"], r["object"]): r["plan_s"] for r in rows if r["arm"] == BASE[arm]}
            ratio = [r["plan_s"] / base[r["seed"], r["object"]] for r in rs if (r["seed"], r["object"]) in base]
            statuses: dict[str, int] = {}
            decisions: dict[str, int] = {}
            for s in solves:
                statuses[s["status"]] = statuses.get(s["status"], 0) + 1
                decisions[s["decision"]] = decisions.get(s["decision"], 0) + 1
            conv = [s for s in solves if s["converged"]]
            entry |= {
                "solves": len(solves),
                "converged_fraction": float(np.mean([s["converged"] for s in solves])) if solves else None,
                "iterations_median": _pct([s["iterations"] for s in solves], 50),
                "iterations_median_converged": _pct([s["iterations"] for s in conv], 50),
                "solve_s_median": _pct([s["time_s"] for s in solves], 50),
                "contacts_met_fraction": float(np.mean([s["contacts_met"] for s in solves])) if solves else None,
                "opposition_met_fraction": float(np.mean([s["opposition_met"] for s in solves])) if solves else None,
                "accepted": decisions.get("accepted", 0),
                "statuses": statuses,
                "decisions": decisions,
                "plan_time_ratio_median": _pct(ratio, 50),
                "plan_time_ratio_p95": _pct(ratio, 95),
            }
        out[arm] = entry
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--out", default=None, help="output JSON (default results/refinement_convergence_<robot>.json)")
    p.add_argument("--per-class", type=int, default=4, help="held-out scenes per training class")
    p.add_argument("--meshes", type=int, default=8, help="validation meshes, one pose each (0-16)")
    p.add_argument("--n-seeds", type=int, default=3, help="rows refined per plan, best first")
    p.add_argument("--max-iter", type=int, default=None, help="IPOPT iterations per solve (default RefineOptions')")
    args = p.parse_args(argv)
    if args.per_class < 0 or not 0 <= args.meshes <= 16 or args.n_seeds < 1:
        p.error("--per-class >= 0, --meshes in 0-16, --n-seeds >= 1")
    from grasp_opt.refine import RefineOptions, refinement_problem
    from kinematics import load_robot
    from sim.trial_log import TrialLog

    options = RefineOptions()
    if args.max_iter is not None:
        options = dataclasses.replace(options, max_iter=args.max_iter)
    out = Path(args.out or f"results/refinement_convergence_{args.robot}.json")
    t = time.perf_counter()
    refinement_problem(load_robot(args.robot), options=options)  # built once, outside the timed plans
    build_s = time.perf_counter() - t
    plan = scenes(args.per_class, args.meshes)
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "object", "arm"))
    t0 = time.time()
    for k, (cls, vm, seed) in enumerate(plan):
        name = cls if vm is None else vm.name
        if all(log.done(seed=seed, object=name, arm=a) for a in ARMS):
            continue
        for row in scene_rows(args.robot, cls, vm, seed, args.n_seeds, options):
            if not log.done(seed=seed, object=name, arm=row["arm"]):
                log.append(row)
        print(
            f"[refinement] {k + 1}/{len(plan)} {name} seed {seed}: {time.time() - t0:.0f} s",
            file=sys.stderr,
            flush=True,
        )
    keys = {(s, c if v is None else v.name) for c, v, s in plan}
    rows = [r for r in log.rows if (r["seed"], r["object"]) in keys]
    payload = {
        "benchmark": "refinement_convergence",
        "config": {**vars(args), "refine_options": dataclasses.asdict(options), "problem_build_s": build_s},
        "summary": summarise(rows),
        "targets": {"converged_fraction": 0.8, "wam_refined_plan_s_median": 1.0, "wam_refined_plan_s_p95": 2.0},
        "note": "plan times are wall clock on a shared machine; compare the refined arm with its base by ratio",
        "provenance": provenance("validation", SEED_OFFSET, sorted({s for _, _, s in plan}), args.robot),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(payload["summary"], indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
