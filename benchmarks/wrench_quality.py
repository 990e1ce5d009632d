"""Wrench-space quality beside sim success: does force closure / the Ferrari-Canny epsilon of the contacts at the
end of closing predict a lift better than the learned score?

    python -m benchmarks.wrench_quality --trials-per-class 4 --out results/wrench_quality.json

Per scene (a ``single`` scene of one of Table 1's classes, the shipped model, arm mode, through
:class:`sim.episode.Episode`): the planner's scored grasps best first, each planned as the planner plans it,
and the first ``--grasps-per-scene`` with a plan executed (the first is the planner's own choice; more give
the ranking more trials to judge). Per executed grasp, :func:`grasp_opt.score.quality.grasp_wrench_quality` on the
harness's hand-object contacts at the end of closing (``TrialOutcome.contacts``), with the object's friction
(its geoms have priority, so their friction is the contacts'), the torque about the object's centre of mass
at its settled pose and the characteristic length of half the object's bounding-box diagonal. MuJoCo's
contact normal points from the pair's first geom to its second, and the record does not say which one is
the hand's, so each normal is turned to point into the object (towards the centre of mass); contacts
pressing less than 0.01 N are dropped.
The learned score is known before execution; the wrench measures only after closing (they see where the
fingers landed), so they are a post-hoc check of the judge and of the score, not a rival predictor.
Reported: ROC AUC (with a 95% bootstrap interval) for success of the learned score, of epsilon, of the
signed epsilon and of force closure, on the same trials: all executed trials, and those that reached
closing with contacts. Rows go to ``<out>.trials.jsonl`` (:class:`sim.trial_log.TrialLog`; a rerun resumes).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, write_json

MIN_NORMAL_FORCE_N = 0.01


def oriented_contacts(contacts, com_world: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Positions ``(m, 3)``, inward unit normals ``(m, 3)`` (into the object: towards ``com_world``) and the
    total normal force (N) of the contacts pressing at least ``MIN_NORMAL_FORCE_N``."""
    kept = [c for c in contacts if c.normal_force >= MIN_NORMAL_FORCE_N]
    if not kept:
        return np.zeros((0, 3)), np.zeros((0, 3)), 0.0
    p = np.array([c.position for c in kept], dtype=float)
    n = np.array([c.normal for c in kept], dtype=float)
    flip = np.einsum("ij,ij->i", n, com_world - p) < 0
    n[flip] *= -1
    return p, n, float(sum(c.normal_force for c in kept))


def target_com(scene) -> np.ndarray:
    """The target's centre of mass (world, m) at its settled pose (the MuJoCo body's inertial offset)."""
    model = scene.model("arm")
    obj = scene.objects[scene.target]
    T = obj.transform_object_to_world
    return T[:3, :3] @ model.body(obj.body).ipos + T[:3, 3]


def quality_fields(scene, outcome) -> dict:
    """The wrench-space quality of ``outcome``'s end-of-closing contacts, as ``wq_*`` row fields."""
    from grasp_opt.score.quality import grasp_wrench_quality

    spec = scene.objects[scene.target].spec
    com = target_com(scene)
    p, n, force = oriented_contacts(outcome.contacts, com)
    L = 0.5 * float(np.linalg.norm(spec.extents))
    q = grasp_wrench_quality(p, n, spec.friction, reference_point=com, torque_length=L)
    return dict(
        mu=spec.friction,
        n_contact_records=len(outcome.contacts),
        total_normal_force=force,
        contact_geoms=sorted({c.hand_geom for c in outcome.contacts}),
        **{f"wq_{k}": v for k, v in q.as_dict().items()},
    )


def scene_rows(robot, cls: str, seed: int, method: str, grasps: int) -> list[dict]:
    """One scene: the method's scored grasps best first, each planned as the planner does
    (:meth:`GraspPlanner.plan_path`, seed + rank), the first ``grasps`` with a plan executed (the first is the
    planner's own choice, :meth:`GraspPlanner.plan`)."""
    from sim.episode import Episode

    ep = Episode.start(robot, "single", seed=seed, object_class=cls)
    scored = ep.score(seed=seed, method=method)
    order = scored.order()
    if scored.max_plan_attempts is not None:
        order = order[: max(scored.max_plan_attempts, grasps)]
    rows = []
    target = ep.target
    for rank, s in enumerate(order):
        if len(rows) == grasps:
            break
        path_seed = int(scored.path_seeds[s]) if scored.path_seeds is not None else seed + rank
        plan = ep.plan_path(scored, scored.theta[s], path_seed)
        if plan is None:
            continue
        t0 = time.perf_counter()
        out = ep.execute(plan, mode="arm")
        row = {"seed": seed, "method": method, "grasp": len(rows), "rank": rank, "class": target.object_class,
               "size": target.size_class, "mass_kg": float(target.mass), "score": float(scored.score[s]),
               "success": out.success, "strict_success": out.strict_success, "failure_reason": out.failure_reason,
               "lift_height": out.lift_height, "approach_used": plan.approach.used if plan.approach else None,
               **quality_fields(ep.scene, out), "trial_s": time.perf_counter() - t0}  # fmt: skip
        rows.append(row)
    if not rows:
        rows.append(
            {
                "seed": seed,
                "method": method,
                "grasp": 0,
                "class": target.object_class,
                "success": False,
                "failure_reason": "no_grasp",
                "score": None,
            }
        )
    return rows


def auc(y, s) -> float:
    """ROC AUC of scores ``s`` for labels ``y`` (NaN when one class is missing); -inf scores rank lowest."""
    from sklearn.metrics import roc_auc_score

    y = np.asarray(y, dtype=bool)
    s = np.asarray(s, dtype=float)
    if y.all() or not y.any():
        return float("nan")
    s = np.where(np.isneginf(s), np.nanmin(s[np.isfinite(s)], initial=0.0) - 1.0, s)
    return float(roc_auc_score(y, s))


def auc_ci(y, s, n_boot: int = 1000, seed: int = 0) -> list[float]:
    """A 95% bootstrap interval of :func:`auc` (trials resampled with replacement; NaN draws dropped)."""
    y, s = np.asarray(y, dtype=bool), np.asarray(s, dtype=float)
    rng = np.random.default_rng(seed)
    draws = [auc(y[i], s[i]) for i in (rng.integers(len(y), size=len(y)) for _ in range(n_boot))]
    draws = [d for d in draws if np.isfinite(d)]
    return [float(np.percentile(draws, 2.5)), float(np.percentile(draws, 97.5))] if draws else [np.nan, np.nan]


def summarise(rows: list[dict]) -> dict:
    out = {}
    subsets = {
        "executed": [r for r in rows if "wq_force_closure" in r],
        "with_contacts": [r for r in rows if r.get("wq_n_contacts", 0) > 0],
    }
    for name, sub in subsets.items():
        y = [r["success"] for r in sub]
        fc = [r["wq_force_closure"] for r in sub]
        measures = {
            "learned_score": [r["score"] for r in sub],
            "epsilon": [r["wq_epsilon"] for r in sub],
            "signed_epsilon": [r["wq_signed_epsilon"] for r in sub],
            "force_closure": fc,
            "n_contacts": [r["wq_n_contacts"] for r in sub],
        }
        out[name] = {
            "trials": len(sub),
            "success_rate": float(np.mean(y)) if sub else float("nan"),
            "force_closure_rate": float(np.mean(fc)) if sub else float("nan"),
            "success_rate_given_force_closure": float(np.mean([r["success"] for r in sub if r["wq_force_closure"]]))
            if any(fc)
            else float("nan"),
            "success_rate_given_no_force_closure": float(
                np.mean([r["success"] for r in sub if not r["wq_force_closure"]])
            )
            if not all(fc)
            else float("nan"),
            "successes": int(sum(y)),
            "auc": {k: auc(y, v) for k, v in measures.items()},
            "auc_95ci_bootstrap": {k: auc_ci(y, v) for k, v in measures.items()},
        }
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--trials-per-class", type=int, default=4)
    p.add_argument("--method", default="paper")
    p.add_argument(
        "--grasps-per-scene",
        type=int,
        default=1,
        help="scored grasps executed per scene, best first (1: the planner's choice)",
    )
    p.add_argument("--seed", type=int, default=0, help="offset of every trial's scene seed")
    p.add_argument("--out", default="results/wrench_quality.json")
    args = p.parse_args(argv)
    out = Path(args.out)
    from kinematics import load_robot
    from sim.objects import NOVEL_CLASSES
    from sim.trial_log import TrialLog

    robot = load_robot(args.robot)
    plan = [
        (c, 20_000 * (i + 1) + args.seed + t) for i, c in enumerate(NOVEL_CLASSES) for t in range(args.trials_per_class)
    ]
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "method", "grasp"))
    t0 = time.time()
    for k, (cls, seed) in enumerate(plan):
        if log.done(seed=seed, method=args.method, grasp=0):
            continue
        for row in scene_rows(robot, cls, seed, args.method, args.grasps_per_scene):
            log.append(row)
            print(
                f"[wrench_quality] scene {k + 1}/{len(plan)} {cls} grasp {row['grasp']}: success {row['success']} "
                f"({row['failure_reason']}), contacts {row.get('wq_n_contacts')}, closure "
                f"{row.get('wq_force_closure')}, eps {row.get('wq_epsilon', float('nan')):.3g}; "
                f"{time.time() - t0:.0f} s",
                file=sys.stderr,
                flush=True,
            )
    seeds = {s for _, s in plan}
    rows = [r for r in log.select(method=args.method) if r["seed"] in seeds and r["grasp"] < args.grasps_per_scene]
    payload = {
        "benchmark": "wrench_quality",
        "config": {
            **vars(args),
            "classes": list(NOVEL_CLASSES),
            "n_edges": 8,
            "min_normal_force_n": MIN_NORMAL_FORCE_N,
        },
        "summary": summarise(rows),
        "failure_reasons": {
            f: sum(str(r["failure_reason"]) == f for r in rows)
            for f in sorted({str(r["failure_reason"]) for r in rows})
        },
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(payload["summary"], indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
