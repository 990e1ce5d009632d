"""``geometric``'s section budget (``GeometricConfig.max_sections``) on the validation split.

    python -m benchmarks.section_budget --robot wam_barrett --per-class 4 --poses 2 --budgets 12,24,48,0

Per scene (held-out training-class scenes and the validation meshes), the sections that fit the hand are
counted first (a plan with a budget of one section reports the count). A budget at least that count searches
every section, so its grasp is the unlimited one's; only the distinct effective budgets are planned and
executed (arm mode, segmented target). Reported per budget (0: unlimited): lift and robust successes with
Wilson intervals, the median and 90th percentile of the plan time, how many scenes the budget cut, and the
approach planner's statuses (count budgets both). Rows go to ``<out>.trials.jsonl``; a rerun resumes.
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


def scenes(per_class: int, poses: int) -> list[tuple[str | None, object, int]]:
    """``(class, validation mesh, seed)`` of the validation split: ``per_class`` held-out scenes of each training
    class, ``poses`` poses of each mesh."""
    from benchmarks.splits import VALIDATION_MESHES, validation_scene_seeds
    from sim.objects import TRAINING_CLASSES

    out = [(c, None, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, per_class, offset=300)]
    for i, vm in enumerate(VALIDATION_MESHES):
        out += [(None, vm, s) for s in validation_scene_seeds(TRAINING_CLASSES[0], poses, offset=600 + 10 * i)]
    return out


def summarise(rows: list[dict]) -> dict:
    from sim.trial_log import wilson

    n = len(rows)
    lifts, robust = sum(r["success"] for r in rows), sum(r["robust_success"] for r in rows)
    plan = [r["plan_s"] for r in rows]
    return {
        "trials": n,
        "lifts": lifts,
        "lift_ci": list(wilson(lifts, n)),
        "robust": robust,
        "robust_ci": list(wilson(robust, n)),
        "plan_s_median": float(np.median(plan)) if plan else None,
        "plan_s_p90": float(np.percentile(plan, 90)) if plan else None,
        "scenes_cut": sum(r["cut"] for r in rows),
        "fallbacks": sum(bool(r["fallback"]) for r in rows),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--per-class", type=int, default=4)
    p.add_argument("--poses", type=int, default=2)
    p.add_argument("--budgets", default="12,24,48,0", help="comma-separated section budgets (0: unlimited)")
    p.add_argument("--out", default=None, help="default results/section_budget_<robot>.json")
    args = p.parse_args(argv)
    budgets = [int(b) for b in args.budgets.split(",")]
    if any(b < 0 for b in budgets):
        p.error("--budgets: counts >= 0 (0: unlimited)")
    out = Path(args.out or f"results/section_budget_{args.robot}.json")
    from benchmarks.splits import validation_dir
    from grasp_opt import PlannerConfig
    from grasp_opt.methods.geometric import GeometricConfig, GeometricGrasps
    from sim.episode import Episode
    from sim.mesh_objects import load_mesh_object
    from sim.trial_log import TrialLog

    base = GeometricConfig()
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "object", "budget"))
    plan_list = scenes(args.per_class, args.poses)
    t0 = time.time()
    for k, (cls, vm, seed) in enumerate(plan_list):
        name = cls if vm is None else vm.name
        if all(log.done(seed=seed, object=name, budget=b) for b in budgets):
            continue
        mesh = None if vm is None else load_mesh_object(validation_dir() / vm.file, mass=vm.mass_kg, progress=None)
        ep = Episode.start(args.robot, "single", seed=seed, object_class=cls, mesh_object=mesh)
        planner = ep.planner(config=PlannerConfig())
        count_method = GeometricGrasps(dataclasses.replace(base, max_sections=1))
        probe = planner.score(ep.observation, seed, None, count_method)
        total = int(probe.diagnostics.get("sections", {}).get("sections", 0))
        done: dict[int, dict] = {}
        for b in budgets:
            effective = total if b == 0 else min(b, total)
            if effective not in done:
                method = GeometricGrasps(dataclasses.replace(base, max_sections=max(effective, 1)))
                tp = time.perf_counter()
                res = planner.plan(ep.observation, seed, None, method)
                plan_s = time.perf_counter() - tp
                outcome = ep.execute(res.plan, mode="arm") if res.ok else None
                approach = [d.status for d in res.approach_attempts]
                done[effective] = {
                    "success": bool(outcome and outcome.success),
                    "robust_success": bool(outcome and outcome.robust_success),
                    "failure_reason": "no_grasp" if outcome is None else outcome.failure_reason,
                    "plan_s": plan_s,
                    "fallback": "fallback" in res.diagnostics,
                    "approach_statuses": approach,
                }
            row = {"seed": seed, "object": name, "budget": b, "sections": total, "cut": effective < total,
                   **done[effective]}  # fmt: skip
            if not log.done(seed=seed, object=name, budget=b):
                log.append(row)
        print(
            f"[section_budget] {k + 1}/{len(plan_list)} {name}: {total} sections, {time.time() - t0:.0f} s",
            file=sys.stderr,
            flush=True,
        )
    seeds = sorted({s for _, _, s in plan_list})
    per = {str(b): summarise(log.select(budget=b)) for b in budgets}
    payload = {
        "benchmark": "section_budget",
        "config": vars(args),
        "results": per,
        "sections_per_scene": sorted(r["sections"] for r in log.select(budget=budgets[0])),
        "provenance": provenance("validation", 0, seeds, args.robot),
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(per, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
