"""Learning curve: validation AUC of the grasp score against the training set's size.

    python -m benchmarks.learning_curve --data data/wam_barrett_train --validation data/wam_barrett_val \\
        --out results/learning_curve_wam_barrett.json

The training scenes are subsampled (whole scenes, ``--repeats`` random subsets per size, seeded); ``--data``
may name several folders (the random labels and the planner-choice rounds), read as one. Each
subset is fitted as ``grasp-opt train`` fits, on the same label (``--label``: robust where every grasp holds it,
else lift) (:func:`grasp_opt.score.training.fit_model`: the regularisation by
cross-validation, the image weight on validation) and scored on the whole validation set (held-out
training-class scenes): the pooled ROC AUC and the within-scene ROC AUC (:mod:`grasp_opt.score.evaluation`, the
mean over validation scenes holding both labels) of the grasp score and of the product with the image term. A curve
that still rises at the full size says more data would help. Writes the JSON and a chart ``<out>.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from benchmarks._common import environment, save_figure, write_json


def subset(data: dict, scenes: np.ndarray) -> dict:
    """The rows of ``data`` whose ``scene_seed`` is in ``scenes`` (per-row arrays only)."""
    keep = np.isin(data["scene_seed"], scenes)
    n = len(data["scene_seed"])
    return {k: (v[keep] if isinstance(v, np.ndarray) and v.ndim and len(v) == n else v) for k, v in data.items()}


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = payload["points"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, label in (
        ("pooled_auc", "pooled AUC, grasp score"),
        ("within_scene_auc", "within-scene AUC, grasp score"),
        ("product_within_scene_auc", "within-scene AUC, score x image term"),
    ):
        x = [np.mean([p["grasps"] for p in pts if p["fraction"] == f]) for f in payload["fractions"]]
        m = [np.nanmean([p[key] for p in pts if p["fraction"] == f]) for f in payload["fractions"]]
        s = [np.nanstd([p[key] for p in pts if p["fraction"] == f]) for f in payload["fractions"]]
        ax.errorbar(x, m, yerr=s, marker="o", capsize=3, label=label)
    ax.axhline(0.5, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("training grasps")
    ax.set_ylabel("validation ROC AUC (held-out scenes)")
    ax.set_ylim(0.4, 1.0)
    ax.set_title(f"Learning curve, {payload['robot']} ({payload['validation_grasps']} validation grasps)")
    ax.legend(fontsize=8)
    return save_figure(fig, out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, nargs="+", help="training dataset folders (grasp-opt dataset)")
    p.add_argument(
        "--validation", required=True, nargs="+", help="validation dataset folders (grasp-opt dataset --validation)"
    )
    p.add_argument("--label", default="auto", choices=["auto", "robust", "lift"], help="as grasp-opt train --label")
    p.add_argument("--fractions", default="0.1,0.2,0.35,0.5,0.75,1.0", help="fractions of the training scenes")
    p.add_argument("--repeats", type=int, default=3, help="random subsets per fraction below 1 (default %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="seed of the subsets (default %(default)s)")
    p.add_argument("--out", required=True, help="output JSON (chart beside it, .png)")
    args = p.parse_args(argv)
    fractions = [float(f) for f in args.fractions.split(",")]
    if any(not 0 < f <= 1 for f in fractions) or args.repeats < 1:
        p.error("--fractions must lie in (0, 1] and --repeats be >= 1")
    from grasp_opt.errors import TrainingDataError
    from grasp_opt.score.datasets import default_label, grasp_labels, load_datasets
    from grasp_opt.score.features import feature_names
    from grasp_opt.score.training import CV_FOLDS, fit_model
    from kinematics import load_robot

    train, val = load_datasets(args.data), load_datasets(args.validation)
    label = default_label(train) if args.label == "auto" else args.label
    y_train, y_val = grasp_labels(train, label), grasp_labels(val, label)
    robot = str(train["robot"])
    names = feature_names(len(load_robot(robot).metadata.closing_directions))
    scenes = np.unique(train["scene_seed"])
    rng = np.random.default_rng(args.seed)
    points = []
    for f in fractions:
        for r in range(1 if f == 1.0 else args.repeats):
            pick = (
                scenes
                if f == 1.0
                else rng.choice(scenes, min(len(scenes), max(CV_FOLDS, round(f * len(scenes)))), replace=False)
            )
            sub = subset(train, pick)
            try:
                model = fit_model(robot, sub, names, val, seed=args.seed, label=label)
            except TrainingDataError as exc:
                print(f"[learning_curve] fraction {f} repeat {r}: skipped ({exc})", file=sys.stderr)
                continue
            v = model.training["validation"]
            row = {
                "fraction": f,
                "repeat": r,
                "scenes": int(len(pick)),
                "grasps": int(len(sub["success"])),
                "positives": int(np.sum(grasp_labels(sub, label))),
                "pooled_auc": v["ranking"]["grasp_score"]["pooled"],
                "within_scene_auc": v["ranking"]["grasp_score"]["within_scene"],
                "product_within_scene_auc": v["ranking"]["product"]["within_scene"],
                "image_weight": model.image_weight,
            }
            points.append(row)
            print(f"[learning_curve] {json.dumps(row)}", file=sys.stderr, flush=True)
    payload = {
        "benchmark": "learning_curve",
        "robot": robot,
        "config": vars(args),
        "fractions": fractions,
        "label": label,
        "training_grasps": int(len(train["success"])),
        "training_scenes": int(len(scenes)),
        "training_positive_fraction": float(np.mean(y_train)),
        "validation_grasps": int(len(val["success"])),
        "validation_positive_fraction": float(np.mean(y_val)),
        "validation_scenes": int(len(np.unique(val["scene_seed"]))),
        "points": points,
        **environment(),
    }
    out = Path(args.out)
    write_json(payload, out)
    chart(payload, out.with_suffix(".png"))
    print(json.dumps({k: payload[k] for k in ("training_grasps", "validation_grasps")}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
