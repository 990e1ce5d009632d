"""Does refinement lift more than its seed, and more than a random move of the same size? On the validation split,
executed in the arm-mode harness (issue #22 item 4).

    python -m benchmarks.refinement_lift --robot wam_barrett --per-class 4 \\
        --out results/refinement_lift_wam_barrett.json

Per scene (held-out training-class scenes, :func:`benchmarks.splits.validation_scene_seeds` at offset 900), the
paper's samples with the same planner seed, three arms, each executed with the whole arm:

- ``sampled``: the samples as they are (``paper``: the best-scored row with a path is executed);
- ``refined``: the best-scored row refined (:func:`grasp_opt.refine.refine`, one seed), put first;
- ``perturbed``: the same row moved by a random step of the refined step's size (the Euclidean norm in theta),
  the first of up to ``--draws`` random directions whose end passes the same exact re-check, rescored, put first.

Only scenes where refinement accepted a step and a perturbation passed the re-check compare the three; the JSON
gives each arm's lift and robust successes over them with Wilson intervals and the scene-by-scene differences.
Rows go to ``<out>.trials.jsonl`` (key seed x arm): a rerun resumes. Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, provenance, write_json

ARMS = ("sampled", "refined", "perturbed")
SEED_OFFSET = 900


def _first(scored, i: int):
    """``scored`` with row ``i`` ranked first (the others by score)."""
    priority = scored.score.copy()
    priority[i] = np.inf
    scored.priority = priority
    return scored


def arm_method(arm: str, draws: int, rng_seed: int):
    """The arm as a grasp method: the paper's rows, then what the arm does to the best one (``diagnostics["lift"]``
    says what was done)."""
    from grasp_opt.methods import GraspMethod, PaperSampling
    from grasp_opt.refine import RefineConfig, refine
    from grasp_opt.refine.refinement import _invalid, _rescore

    class Arm(GraspMethod):
        name = f"paper_{arm}"

        def propose(self, ctx, candidates):
            scored = PaperSampling().propose(ctx, candidates)
            scored.method = self.name
            if arm == "sampled" or len(scored) == 0:
                return scored
            ref = refine(scored, RefineConfig(n_seeds=1))
            e = ref.diagnostics["refinement"][0]
            i = e["row"]
            step = float(np.linalg.norm(ref.theta[i] - scored.theta[i]))
            info = {"row": i, "refined": e["decision"] == "accepted", "status": e["status"],
                    "converged": e["converged"], "step_norm": step}  # fmt: skip
            if arm == "refined" or not info["refined"]:
                ref.diagnostics["lift"] = info
                return _first(ref, i)
            rng = np.random.default_rng(rng_seed)
            theta0, c0 = scored.theta[i], scored.transform_hand_to_world[i][:3, 3]
            info["perturbed"] = False
            for k in range(draws):
                d = rng.normal(size=theta0.shape)
                theta = ctx.robot.limits.clip(theta0 + d * info["step_norm"] / np.linalg.norm(d))
                if _invalid(ctx, theta, c0, RefineConfig().sizes.reach_m) is None:
                    new = _rescore(ctx, theta)
                    for key in ("theta", "transform_hand_to_world", "log_p_cloud", "log_p_image", "features"):
                        getattr(scored, key)[i] = new[key]
                    info.update(perturbed=True, draws=k + 1)
                    break
            scored.diagnostics["lift"] = info
            return _first(scored, i)

    return Arm()


def trial_rows(robot_name: str, cls: str, seed: int, draws: int) -> list[dict]:
    from sim.episode import Episode

    ep = Episode.start(robot_name, "single", seed=seed, object_class=cls)
    planner = ep.planner()
    rows = []
    for arm in ARMS:
        t = time.perf_counter()
        res = planner.plan(ep.observation, seed, None, arm_method(arm, draws, seed))
        plan_s = time.perf_counter() - t
        out = ep.execute(res.plan, mode="arm") if res.ok else None
        info = res.diagnostics.get("lift", {})
        rows.append(
            {
                "seed": seed,
                "object": cls,
                "arm": arm,
                "ok": bool(res.ok),
                "plan_s": plan_s,
                "success": bool(out and out.success),
                "robust_success": bool(out and out.robust_success),
                "failure_reason": "no_grasp" if out is None else out.failure_reason,
                "score": float(res.score) if res.ok else None,
                **info,
            }
        )
    return rows


def summarise(rows: list[dict]) -> dict:
    from sim.trial_log import wilson

    by_seed: dict[int, dict[str, dict]] = {}
    for r in rows:
        by_seed.setdefault(r["seed"], {})[r["arm"]] = r
    compared = [
        s
        for s, a in by_seed.items()
        if len(a) == len(ARMS) and a["refined"].get("refined") and a["perturbed"].get("perturbed")
    ]
    out = {"scenes": len(by_seed), "compared_scenes": len(compared)}
    for arm in ARMS:
        rs = [by_seed[s][arm] for s in compared]
        n, lifts, robust = len(rs), sum(r["success"] for r in rs), sum(r["robust_success"] for r in rs)
        out[arm] = {"lifts": lifts, "lift_ci": list(wilson(lifts, n)), "robust": robust,
                    "robust_ci": list(wilson(robust, n))}  # fmt: skip
    for a, b in (("refined", "sampled"), ("refined", "perturbed"), ("perturbed", "sampled")):
        only_a = sum(by_seed[s][a]["success"] and not by_seed[s][b]["success"] for s in compared)
        only_b = sum(by_seed[s][b]["success"] and not by_seed[s][a]["success"] for s in compared)
        out[f"{a}_vs_{b}"] = {f"only_{a}": only_a, f"only_{b}": only_b}
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--out", default=None, help="output JSON (default results/refinement_lift_<robot>.json)")
    p.add_argument("--per-class", type=int, default=4, help="held-out scenes per training class")
    p.add_argument("--draws", type=int, default=20, help="random directions tried for the perturbation")
    args = p.parse_args(argv)
    if args.per_class < 1 or args.draws < 1:
        p.error("--per-class and --draws must be >= 1")
    from benchmarks.splits import validation_scene_seeds
    from sim.objects import TRAINING_CLASSES
    from sim.trial_log import TrialLog

    out = Path(args.out or f"results/refinement_lift_{args.robot}.json")
    plan = [(c, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, args.per_class, offset=SEED_OFFSET)]
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "arm"))
    t0 = time.time()
    for k, (cls, seed) in enumerate(plan):
        if all(log.done(seed=seed, arm=a) for a in ARMS):
            continue
        for row in trial_rows(args.robot, cls, seed, args.draws):
            if not log.done(seed=seed, arm=row["arm"]):
                log.append(row)
        print(
            f"[refinement_lift] {k + 1}/{len(plan)} {cls} seed {seed}: {time.time() - t0:.0f} s",
            file=sys.stderr,
            flush=True,
        )
    seeds = {s for _, s in plan}
    rows = [r for r in log.rows if r["seed"] in seeds]
    payload = {
        "benchmark": "refinement_lift",
        "config": vars(args),
        "summary": summarise(rows),
        "provenance": provenance("validation", SEED_OFFSET, sorted(seeds), args.robot),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(payload["summary"], indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
