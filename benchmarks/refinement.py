"""Sampling against sampling + refinement at equal wall-clock budgets (DESIGN.md section 5; issue 11).

    python -m benchmarks.refinement --robot wam_barrett --out results/refinement_wam_barrett.json \\
        --trials-per-class 2 --budgets 0.25,0.5,1,2

Per trial: a ``single`` scene of one of the 13 novel classes (the Table 1 seeds: class offset + trial), the
simulated sensors, the planner with the shipped model, and the arm-mode harness, for every budget and both
arms on the same scene:

- ``sampling``: the paper's sampling for the whole budget (more samples in the same time;
  :class:`grasp_opt.methods.RefinedSampling` with ``refine=False``);
- ``refined``: sampling for ``--sampling-share`` of the budget, then IPOPT refinement of the best seeds,
  best first, until the budget is spent (at most ``--n-seeds``; ``paper_refined``).

The budget bounds the method's stage (sampling + features + score + refinement); the plan time (also the
cloud preparation, candidates and the approach planning, the same for both arms) is recorded beside it.
Rows go to ``<out>.trials.jsonl`` (:class:`sim.trial_log.TrialLog`, key seed x arm x budget): a rerun resumes.
Writes the JSON (success, score and stage times per arm and budget; what refinement did to the score of the
chosen grasp, and the success of the grasps it changed) and ``<out>.png`` (success against budget, both arms).
Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, novel_classes, save_figure, write_json

ARMS = ("sampling", "refined")
STAGES = ("preprocess", "candidates", "sampling", "features", "score", "refinement", "planning")


def method_for(arm: str, budget_s: float, n_seeds: int, share: float):
    from grasp_opt.methods import RefinedSampling

    if arm == "sampling":
        return RefinedSampling(time_budget_s=budget_s, refine=False)
    return RefinedSampling(n_seeds=n_seeds, time_budget_s=budget_s, sampling_share=share)


def trial_row(robot, cls: str, seed: int, arm: str, budget_s: float, n_seeds: int, share: float) -> dict:
    from sim.episode import run_episode

    t0 = time.perf_counter()
    ep = run_episode(robot, "single", seed, method=method_for(arm, budget_s, n_seeds, share), mode="arm",
                     object_class=cls)  # fmt: skip
    row = ep.record()
    row.update(arm=arm, budget_s=budget_s, trial_s=time.perf_counter() - t0)
    res = ep.result
    t = res.timings
    row["method_s"] = sum(t.get(k, 0.0) for k in ("sampling", "features", "score", "refinement"))
    row["n_samples"], row["n_feasible"] = res.n_samples, res.n_feasible
    report = res.diagnostics.get("refinement", [])
    solved = [e for e in report if "iterations" in e]
    row["refinement"] = {
        "solves": len(solved),
        "accepted": sum(e.get("decision") == "accepted" for e in solved),
        "iterations": [e["iterations"] for e in solved],
        "solve_s": [e["time_s"] for e in solved],
        "status": [e["status"] for e in solved],
        "decisions": [e.get("decision") for e in report],
        "score_gain": [e["score_refined"] - e["score_seed"] for e in solved if e.get("decision") == "accepted"],
    }
    # was the executed grasp one that refinement changed?
    chosen = [e for e in solved if e.get("decision") == "accepted" and res.ok
              and abs(e["score_refined"] - float(res.score)) < 1e-9]  # fmt: skip
    row["chosen_refined"] = bool(chosen)
    row["chosen_score_seed"] = chosen[0]["score_seed"] if chosen else None
    return row


def summarise(rows: list[dict], budgets: list[float]) -> dict:
    out = {}
    for arm in ARMS:
        per = {}
        for b in budgets:
            rs = [r for r in rows if r["arm"] == arm and r["budget_s"] == b]
            if not rs:
                continue
            ok = [r for r in rs if r["prediction"]]
            solves = [s for r in rs for s in r["refinement"]["solve_s"]]
            iters = [i for r in rs for i in r["refinement"]["iterations"]]
            per[str(b)] = {
                "trials": len(rs),
                "success_rate": float(np.mean([r["success"] for r in rs])),
                "prediction_rate": float(np.mean([r["prediction"] for r in rs])),
                "score_median": float(np.median([r["score"] for r in ok])) if ok else None,
                "score_success_mean": _mean([r["score"] for r in ok if r["success"]]),
                "score_failure_mean": _mean([r["score"] for r in ok if not r["success"]]),
                "plan_s_median": float(np.median([r["plan_s"] for r in rs])),
                "method_s_median": float(np.median([r["method_s"] for r in rs])),
                "stage_s_median": {k: float(np.median([r["plan_timings"].get(k, 0.0) for r in rs])) for k in STAGES},
                "samples_median": float(np.median([r["n_samples"] for r in rs])),
                "feasible_median": float(np.median([r["n_feasible"] for r in rs])),
                "solves": len(solves),
                "solve_s_median": float(np.median(solves)) if solves else None,
                "iterations_median": float(np.median(iters)) if iters else None,
                "accepted": sum(r["refinement"]["accepted"] for r in rs),
                "chosen_refined": sum(r["chosen_refined"] for r in rs),
                "success_when_chosen_refined": _mean([r["success"] for r in rs if r["chosen_refined"]]),
                "success_when_not_refined": _mean([r["success"] for r in rs if not r["chosen_refined"]]),
                "failure_reasons": {
                    f: sum(str(r["failure_reason"]) == f for r in rs)
                    for f in sorted({str(r["failure_reason"]) for r in rs})
                },  # fmt: skip
            }
        out[arm] = per
    gain = {}
    for b in budgets:
        a, r = out["sampling"].get(str(b)), out["refined"].get(str(b))
        if a and r:
            gain[str(b)] = 100.0 * (r["success_rate"] - a["success_rate"])
    out["success_gain_points"] = gain
    return out


def _mean(v):
    return float(np.mean(v)) if len(v) else None


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = payload["summary"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for arm, style in zip(ARMS, ("o-", "s-"), strict=True):
        bs = [float(b) for b in s[arm]]
        ax.plot(bs, [100 * s[arm][str(b)]["success_rate"] for b in bs], style, label=arm)
        bx.plot(bs, [s[arm][str(b)]["plan_s_median"] for b in bs], style, label=f"{arm}: plan")
    budgets = [float(b) for b in s["sampling"]]
    ax.set_xscale("log")
    ax.set_xticks(budgets, [f"{b:g}" for b in budgets])
    ax.minorticks_off()
    ax.set_xlabel("budget per plan (s)")
    ax.set_ylabel("grasp success (%)")
    ax.set_ylim(0, 100)
    c = payload["config"]
    ax.set_title(f"{c['robot']}: {c['trials_per_class']} trials x {len(c['classes'])} classes per point", fontsize=10)
    ax.legend()
    bx.set_xscale("log")
    bx.set_yscale("log")
    bx.set_xticks(budgets, [f"{b:g}" for b in budgets])
    bx.minorticks_off()
    bx.set_xlabel("budget per plan (s)")
    bx.set_ylabel("median plan time (s)")
    bx.legend()
    return save_figure(fig, out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--out", default=None, help="output JSON (default results/refinement_<robot>.json)")
    p.add_argument("--trials-per-class", type=int, default=2)
    p.add_argument("--budgets", default="0.25,0.5,1,2", help="comma-separated seconds per plan")
    p.add_argument("--classes", default=None, help="comma-separated subset of the novel classes")
    p.add_argument("--n-seeds", type=int, default=12,
                   help="most seeds refined per plan, best first, while the budget lasts")  # fmt: skip
    p.add_argument("--sampling-share", type=float, default=0.5, help="share of the budget spent sampling")
    p.add_argument("--seed", type=int, default=0, help="offset of every scene seed")
    args = p.parse_args(argv)
    budgets = [float(b) for b in args.budgets.split(",")]
    if args.trials_per_class < 1 or any(b <= 0 for b in budgets):
        p.error("--trials-per-class must be >= 1 and every budget positive")
    out = Path(args.out or f"results/refinement_{args.robot}.json")
    import sim  # noqa: F401
    from grasp_opt.refine import refinement_problem
    from kinematics import load_robot
    from sim.objects import NOVEL_CLASSES
    from sim.trial_log import TrialLog

    classes = novel_classes(p, args.classes)
    robot = load_robot(args.robot)
    t = time.perf_counter()
    refinement_problem(robot)  # built once, outside the timed plans (as a long-running planner would)
    build_s = time.perf_counter() - t
    plan = [(c, 10_000 * (NOVEL_CLASSES.index(c) + 1) + args.seed + k, b, arm)
            for k in range(args.trials_per_class) for c in classes for b in budgets for arm in ARMS]  # fmt: skip
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "arm", "budget_s"))
    t0 = time.time()
    for k, (cls, seed, b, arm) in enumerate(plan):
        if log.done(seed=seed, arm=arm, budget_s=b):
            continue
        row = trial_row(robot, cls, seed, arm, b, args.n_seeds, args.sampling_share)
        log.append(row)
        print(f"[refinement] {k + 1}/{len(plan)} {cls} seed {seed} {arm}@{b:g}s: success {row['success']} "
              f"({row['failure_reason']}), score {row['score']}, method {row['method_s']:.2f} s, plan "
              f"{row['plan_s']:.2f} s, refined {row['refinement']['accepted']}/{row['refinement']['solves']}; "
              f"{time.time() - t0:.0f} s", file=sys.stderr, flush=True)  # fmt: skip
    keys = {(s, a, b) for _, s, b, a in plan}
    rows = [r for r in log.rows if (r["seed"], r["arm"], r["budget_s"]) in keys]
    payload = {
        "benchmark": "refinement",
        "config": {**vars(args), "budgets": budgets, "classes": classes, "problem_build_s": build_s},
        "summary": summarise(rows, budgets),
        "targets": {"success_gain_points": 10.0, "refined_plan_s_median": 0.5},
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    chart(payload, out.with_suffix(".png"))
    print(json.dumps(payload["summary"]["success_gain_points"], indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
