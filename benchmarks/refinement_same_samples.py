"""What refinement does to the grasp the planner would execute: the paper's top-1 against its refinement, on the
same samples (issue 11: "does it climb the score into grasps that fail?").

    python -m benchmarks.refinement_same_samples --robot wam_barrett \\
        --out results/refinement_same_samples_wam_barrett.json --trials-per-class 8

Per trial: a ``single`` scene of one of the 13 novel classes (the Table 1 seeds), the simulated sensors, the
planner with the shipped model and its default sample budget, and the arm-mode harness, twice on the same
scene with the same planner seed, so both arms draw the same samples (``--max-iter``
changes the refined arm's IPOPT iteration budget, to see what a longer climb of the score does):

- ``sampled``: the paper's method (``paper``: the best-scored sample with a plan is executed);
- ``refined``: the same samples, the best-scored one refined by IPOPT on the learned score
  (:class:`grasp_opt.methods.RefinedSampling` with ``n_seeds=1``, no time budget); the refined configuration
  replaces it only when it passes the exact re-check and scores higher, and is then executed.

Unlike :mod:`benchmarks.refinement` (equal wall-clock budgets, where refinement also costs samples), this
isolates the refinement step: the two arms differ only where the refined top-1 was accepted and executed.
The JSON gives both arms' success, the scene-by-scene table (both lift, only refined, only sampled, neither)
with an exact sign test over the scenes that differ, the score before and after refinement, and the same
figures over the scenes where the refined grasp was the one executed. Rows go to ``<out>.trials.jsonl``
(:class:`sim.trial_log.TrialLog`, key seed x arm): a rerun resumes. Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from math import comb
from pathlib import Path

import numpy as np

from benchmarks._common import environment, novel_classes, write_json

ARMS = ("sampled", "refined")


def method_for(arm: str, options=None):
    from grasp_opt.refine import RefinedSampling

    return RefinedSampling(n_seeds=1, refine=arm == "refined", options=options)


def trial_row(robot, cls: str, seed: int, arm: str, options=None) -> dict:
    from sim.episode import run_episode

    t0 = time.perf_counter()
    ep = run_episode(robot, "single", seed, method=method_for(arm, options), mode="arm", object_class=cls)
    row = ep.record()
    row.update(arm=arm, trial_s=time.perf_counter() - t0)
    res = ep.result
    report = [e for e in res.diagnostics.get("refinement", []) if "iterations" in e]
    top = report[0] if report else {}
    row["refinement"] = {
        k: top.get(k)
        for k in (
            "status",
            "iterations",
            "time_s",
            "decision",
            "score_seed",
            "score_refined",
            "theta_shift_max",
            "centre_shift_m",
        )
    }
    row["executed_refined"] = bool(
        top.get("decision") == "accepted" and res.ok and abs(top["score_refined"] - float(res.score)) < 1e-9
    )
    return row


def sign_test_p(a: int, b: int) -> float:
    """Two-sided exact sign test of ``a`` against ``b`` discordant pairs (1.0 when there are none)."""
    n = a + b
    if n == 0:
        return 1.0
    tail = sum(comb(n, k) for k in range(min(a, b) + 1)) / 2**n
    return float(min(1.0, 2 * tail))


def paired(rows: list[dict], seeds: set | None = None) -> dict:
    """Success of both arms over the scenes both ran (restricted to ``seeds`` when given), scene by scene."""
    by: dict[int, dict[str, bool]] = {}
    for r in rows:
        by.setdefault(r["seed"], {})[r["arm"]] = bool(r["success"])
    scenes = [s for s, v in by.items() if len(v) == 2 and (seeds is None or s in seeds)]
    both = sum(by[s]["sampled"] and by[s]["refined"] for s in scenes)
    only_r = sum(by[s]["refined"] and not by[s]["sampled"] for s in scenes)
    only_s = sum(by[s]["sampled"] and not by[s]["refined"] for s in scenes)
    n = len(scenes)
    return {
        "scenes": n,
        "sampled_success": (both + only_s) / n if n else None,
        "refined_success": (both + only_r) / n if n else None,
        "gain_points": 100.0 * (only_r - only_s) / n if n else None,
        "both": both,
        "only_refined": only_r,
        "only_sampled": only_s,
        "neither": n - both - only_r - only_s,
        "sign_test_p": sign_test_p(only_r, only_s),
    }


def summarise(rows: list[dict]) -> dict:
    refined = [r for r in rows if r["arm"] == "refined"]
    executed = {r["seed"] for r in refined if r["executed_refined"]}
    gains = [r["refinement"]["score_refined"] - r["refinement"]["score_seed"] for r in refined if r["executed_refined"]]
    status: dict[str, int] = {}
    decision: dict[str, int] = {}
    for r in refined:
        st, dec = r["refinement"]["status"], r["refinement"]["decision"]
        if st is not None:
            status[st] = status.get(st, 0) + 1
        decision[str(dec)] = decision.get(str(dec), 0) + 1
    return {
        "all_scenes": paired(rows),
        "scenes_where_the_refined_grasp_was_executed": paired(rows, executed),
        "score_gain_median_when_executed": float(np.median(gains)) if gains else None,
        "solve_status": status,
        "decisions": decision,
        "solve_s_median": float(np.median([r["refinement"]["time_s"] for r in refined if r["refinement"]["time_s"]]))
        if any(r["refinement"]["time_s"] for r in refined)
        else None,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--out", default=None, help="output JSON (default results/refinement_same_samples_<robot>.json)")
    p.add_argument("--trials-per-class", type=int, default=4)
    p.add_argument("--classes", default=None, help="comma-separated subset of the novel classes")
    p.add_argument("--seed", type=int, default=0, help="offset of every scene seed")
    p.add_argument("--max-iter", type=int, default=None, help="IPOPT iterations per solve (default RefineOptions')")
    args = p.parse_args(argv)
    if args.trials_per_class < 1:
        p.error("--trials-per-class must be >= 1")
    from grasp_opt.refine import RefineOptions

    options = RefineOptions()
    if args.max_iter is not None:
        options = dataclasses.replace(options, max_iter=args.max_iter)
    out = Path(args.out or f"results/refinement_same_samples_{args.robot}.json")
    import sim  # noqa: F401
    from grasp_opt.refine import refinement_problem
    from kinematics import load_robot
    from sim.objects import NOVEL_CLASSES
    from sim.trial_log import TrialLog

    classes = novel_classes(p, args.classes)
    robot = load_robot(args.robot)
    refinement_problem(robot, options=options)  # built once, as a long-running planner would
    plan = [
        (c, 10_000 * (NOVEL_CLASSES.index(c) + 1) + args.seed + k, arm)
        for k in range(args.trials_per_class)
        for c in classes
        for arm in ARMS
    ]
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "arm"))
    t0 = time.time()
    for k, (cls, seed, arm) in enumerate(plan):
        if log.done(seed=seed, arm=arm):
            continue
        row = trial_row(robot, cls, seed, arm, options)
        log.append(row)
        print(
            f"[refinement_same_samples] {k + 1}/{len(plan)} {cls} seed {seed} {arm}: success {row['success']} "
            f"({row['failure_reason']}), score {row['score']}, executed refined {row['executed_refined']}; "
            f"{time.time() - t0:.0f} s",
            file=sys.stderr,
            flush=True,
        )
    keys = {(s, a) for _, s, a in plan}
    rows = [r for r in log.rows if (r["seed"], r["arm"]) in keys]
    payload = {
        "benchmark": "refinement_same_samples",
        "config": {**vars(args), "classes": classes, "refine_options": dataclasses.asdict(options)},
        "summary": summarise(rows),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    s = payload["summary"]
    print(
        f"all scenes: {s['all_scenes']}\nwhere the refined grasp was executed: "
        f"{s['scenes_where_the_refined_grasp_was_executed']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
