"""Where the argmax lands: the labels of the planner's first choice in planner-choice datasets.

    python -m benchmarks.planner_rounds --data data/wam_barrett_val_round0 data/wam_barrett_val_round1 \\
        --out results/planner_rounds_wam_barrett.json

Each folder is labelled by ``grasp-opt dataset --source planner --model M`` (docs/training.md, "Planner-choice
rounds"), best on held-out scenes (``--validation``), one folder per model. Per folder: the model (path and
SHA-256, from ``dataset.json``), and over its scenes the lift and robust rates (Wilson 95% intervals) of the
first ``score_top`` row (the model's argmax among the rows with a path: what ``plan()`` executes with the
``paper`` method), of the best refined row where a refinement was accepted (``paper_refined``'s choice), and of
every ``score_top`` row. A round that helps raises the first choice's rate on the same scenes. The shards are
read as stored (no feature is recomputed), so no simulator is needed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from benchmarks._common import environment, write_json


def _rate(y: np.ndarray) -> dict:
    from sim.trial_log import wilson

    n, k = int(len(y)), int(np.sum(y))
    return {"n": n, "count": k, "rate": k / n if n else None, "ci": list(wilson(k, n)) if n else None}


def round_figures(data: dict) -> dict:
    """The first choice's, the refined choice's and every top row's lift and robust rates in ``data`` (a
    planner-choice dataset as :func:`grasp_opt.score.datasets.load_dataset` reads it; rows in labelling order)."""
    src, scene = np.asarray(data["source"]), np.asarray(data["scene_seed"])
    if not np.isin(src, ("score_top", "refined")).any():
        raise ValueError("no score_top or refined row: label the folder with grasp-opt dataset --source planner")
    first, refined = [], []
    for s in np.unique(scene):
        rows = np.flatnonzero(scene == s)
        top = rows[src[rows] == "score_top"]
        ref = rows[src[rows] == "refined"]
        if len(top):
            first.append(top[0])
        if len(ref):
            refined.append(ref[0])
    every = np.flatnonzero(src == "score_top")
    out = {"scenes": int(len(np.unique(scene))), "scenes_without_a_choice": int(len(np.unique(scene)) - len(first))}
    for name, rows in (("first_choice", first), ("refined_choice", refined), ("every_score_top", every)):
        rows = np.asarray(rows, int)
        out[name] = {
            "lift": _rate(np.asarray(data["success"], bool)[rows]),
            "robust": _rate(np.asarray(data["robust"], bool)[rows]),
        }
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, nargs="+", help="planner-choice dataset folders, one per model")
    p.add_argument("--out", required=True, help="output JSON")
    args = p.parse_args(argv)
    from grasp_opt.score.datasets import dataset_info, load_dataset

    rounds = []
    for folder in args.data:
        info = dataset_info(folder)
        cfg = info["config"]
        if cfg.get("source") != "planner":
            p.error(f"{folder} holds {cfg.get('source', 'random')} labels; label it with --source planner --model M")
        row = {
            "data": str(folder),
            "split": info["split"],
            "model": cfg.get("model"),
            "model_sha256": info.get("model_sha256"),
            **round_figures(load_dataset(folder, recompute_features=False)),
        }
        rounds.append(row)
        first = row["first_choice"]["robust"]
        print(
            f"[planner_rounds] {folder}: first choice robust {first['count']}/{first['n']} scenes "
            f"(model {Path(str(row['model'])).name})",
            file=sys.stderr,
        )
    payload = {"benchmark": "planner_rounds", "config": vars(args), "rounds": rounds, **environment()}
    write_json(payload, args.out)
    print(json.dumps([{k: r[k] for k in ("data", "scenes", "first_choice")} for r in rounds], indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
