"""The paper's Table 1: grasping single novel objects (13 classes) with wam_barrett, random poses.

    python -m benchmarks.table1 --robot wam_barrett --trials-per-class 10 --method paper \\
        --out results/table1_paper.json

Per trial: a ``single`` scene of the class (seed = trial index + class offset), the simulated sensors, the
planner (shipped model unless ``--model``), and, when it returns a grasp and a plan, the arm-mode harness
following the planned path. "Prediction" = the planner returned a grasp and a plan; "success" = the object
was lifted and held (DESIGN.md section 6); "strict" adds the slip thresholds. Aggregated per class, per size
(small / medium / large) and overall; ``--mesh PATH`` runs the trials on a user mesh instead of the classes.
Rows are appended to ``<out>.trials.jsonl`` as they finish: a rerun continues where it stopped. Writes the
JSON and a bar chart ``<out>.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, write_json

KEYS = ("prediction_rate", "success_rate", "strict_success_rate")


def _aggregate(rows: list[dict]) -> dict:
    if not rows:
        return {"trials": 0, **{k: float("nan") for k in KEYS}}
    return {
        "trials": len(rows),
        "prediction_rate": float(np.mean([r["prediction"] for r in rows])),
        "success_rate": float(np.mean([r["success"] for r in rows])),
        "strict_success_rate": float(np.mean([r["strict_success"] for r in rows])),
    }


def run_trial_row(robot, cls: str | None, mesh, seed: int, method: str, model, budget) -> dict:
    from grasp_opt import GraspPlanner
    from sim.harness import run_trial
    from sim.scene import make_scene

    t0 = time.perf_counter()
    scene = make_scene("single", robot, seed=seed, object_class=cls, mesh_object=mesh)
    obs, truth = scene.observe()
    planner = GraspPlanner(scene.robot, model=model)
    t = time.perf_counter()
    res = planner.plan(obs, seed=seed, budget=budget, method=method)
    plan_s = time.perf_counter() - t
    row = {
        "class": truth.objects[0].object_class,
        "size": truth.objects[0].size_class,
        "seed": seed,
        "method": method,
        "prediction": bool(res.ok),
        "plan_s": plan_s,
        "plan_reason": res.reason,
        "success": False,
        "strict_success": False,
        "failure_reason": "no_grasp" if not res.ok else None,
    }
    if res.ok:
        out = run_trial(scene, res, path=res.path, mode="arm")
        row.update(success=out.success, strict_success=out.strict_success, failure_reason=out.failure_reason,
                   lift_height=out.lift_height, slip_translation=out.slip_translation,
                   slip_rotation_deg=out.slip_rotation_deg, score=res.score)  # fmt: skip
    row["trial_s"] = time.perf_counter() - t0
    return row


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = payload["per_class"]
    names = list(per)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(12, 4.5))
    ax.bar(x - 0.2, [per[n]["prediction_rate"] * 100 for n in names], 0.4, label="prediction")
    ax.bar(x + 0.2, [per[n]["success_rate"] * 100 for n in names], 0.4, label="grasp success")
    ax.set_xticks(x, [n.replace("_", "\n") for n in names], fontsize=8)
    ax.set_ylabel("%")
    ax.set_ylim(0, 100)
    o = payload["overall"]
    ax.set_title(
        f"Table 1 ({payload['config']['robot']}, method {payload['config']['method']}): overall prediction "
        f"{o['prediction_rate'] * 100:.1f}%, success {o['success_rate'] * 100:.1f}% "
        f"({o['trials']} trials; paper: 81.3% / 76%)",
        fontsize=10,
    )
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--trials-per-class", type=int, default=10)
    p.add_argument("--method", default="paper", choices=["paper", "image_only"])
    p.add_argument("--model", default=None, help="model JSON (default: the shipped one)")
    p.add_argument("--budget", type=int, default=None, help="sampling attempts per plan (default: planner's)")
    p.add_argument("--mesh", default=None, help="run on this user mesh (OBJ/STL/PLY, metres) instead of the classes")
    p.add_argument("--mesh-scale", type=float, default=1.0)
    p.add_argument("--out", default=None)
    args = p.parse_args(argv)
    out = Path(args.out or f"results/table1_{args.method}.json")
    import sim  # noqa: F401
    from kinematics import load_robot
    from sim.objects import NOVEL_CLASSES

    robot = load_robot(args.robot)
    mesh = None
    if args.mesh:
        from sim.mesh_objects import load_mesh_object

        mesh = load_mesh_object(args.mesh, scale=args.mesh_scale)
        plan = [(None, 5000 + t) for t in range(args.trials_per_class)]
    else:
        plan = [(c, 10_000 * (i + 1) + t) for i, c in enumerate(NOVEL_CLASSES) for t in range(args.trials_per_class)]
    log = out.with_suffix(".trials.jsonl")
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = [json.loads(line) for line in log.read_text().splitlines()] if log.is_file() else []
    done = {(r["seed"], r["method"]) for r in rows}
    t0 = time.time()
    for k, (cls, seed) in enumerate(plan):
        if (seed, args.method) in done:
            continue
        row = run_trial_row(robot, cls, mesh, seed, args.method, args.model, args.budget)
        rows.append(row)
        with open(log, "a") as fh:
            fh.write(json.dumps(row, default=float) + "\n")
        ok = sum(r["success"] for r in rows)
        print(f"[table1] {k + 1}/{len(plan)} {row['class']}: prediction {row['prediction']}, success {row['success']}"
              f" ({row['failure_reason']}); {ok}/{len(rows)} successes, {time.time() - t0:.0f} s", file=sys.stderr,
              flush=True)  # fmt: skip
    rows = [r for r in rows if r["method"] == args.method]
    classes = sorted({r["class"] for r in rows}, key=lambda c: (list(NOVEL_CLASSES) + [c]).index(c))
    payload = {
        "benchmark": "table1",
        "config": {**vars(args), "classes": classes},
        "per_class": {c: _aggregate([r for r in rows if r["class"] == c]) for c in classes},
        "per_size": {s: _aggregate([r for r in rows if r["size"] == s]) for s in ("small", "medium", "large")},
        "overall": _aggregate(rows),
        "plan_s_median": float(np.median([r["plan_s"] for r in rows])) if rows else float("nan"),
        "failure_reasons": {
            f: sum(str(r["failure_reason"]) == f for r in rows)
            for f in sorted({str(r["failure_reason"]) for r in rows})
        },  # fmt: skip
        "seeds": [r["seed"] for r in rows],
        "paper": {"prediction_rate": 0.813, "success_rate": 0.76},
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    chart(payload, out.with_suffix(".png"))
    print(json.dumps({k: payload[k] for k in ("overall", "per_size", "plan_s_median")}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
