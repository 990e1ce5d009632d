"""Does the learned score rank where the planner's argmax lands? Its top-1 against a random choice among the same
feasible candidates, and against its own ranks 2 and 3, on labelled validation scenes.

    grasp-opt dataset --robot wam_barrett --validation --out DATA --trials 1100
    python -m benchmarks.score_ranking --data DATA --out results/score_ranking_wam_barrett.json

Per scene of a validation dataset (held-out training-class scenes, ``grasp-opt dataset --validation``), the
candidates are the scene's first ``per_scene`` labelled grasps: the random draws among the planner's feasible,
plannable configurations, before the perturbed copies of successes the labelling adds (:mod:`sim.dataset`).
The model scores them (log P(y=1 | theta, R) + w log P(y=1 | theta, I), the planner's ranking); per scene the
label of its best (top-1), second and third, the mean label of the candidates (the expected label of a random
choice among them), and whether any candidate holds (the best any ranking of them can do: a scene without a
success among its candidates caps every score's top-1 and its gain over random). Reported: the rates over scenes,
the top-1's gain over random with a 95% bootstrap interval over scenes, and the exact sign test of top-1 against
rank 2 on the scenes where they differ. Labels are the dataset's, as labelled by the floating-hand harness, not a
new execution: ``--label`` ``robust`` (held through the disturbance; the default where every grasp holds it) or
``lift``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from benchmarks._common import environment, model_hashes, run_state, write_json
from benchmarks.runner.compare import sign_test_p

__all__ = ["ranking_figures", "main"]

MIN_CANDIDATES = 3  # a scene needs ranks 1-3 among its candidates


def ranking_figures(score: np.ndarray, label: np.ndarray, scene: np.ndarray, per_scene: int, seed: int = 0) -> dict:
    """The figures of the module docstring from aligned ``score`` (higher first), ``label`` (bool) and ``scene``
    (its id) arrays; a scene's candidates are its first ``per_scene`` rows in order."""
    top, second, third, rand, best = [], [], [], [], []
    for s in np.unique(scene):
        idx = np.flatnonzero(scene == s)[:per_scene]
        if len(idx) < MIN_CANDIDATES:
            continue
        order = idx[np.argsort(-score[idx], kind="stable")]
        y = label.astype(float)
        top.append(y[order[0]])
        second.append(y[order[1]])
        third.append(y[order[2]])
        rand.append(y[idx].mean())
        best.append(y[idx].max())
    top, second, third, rand, best = map(np.asarray, (top, second, third, rand, best))
    n = len(top)
    rng = np.random.default_rng(seed)
    gains = top - rand
    boot = [gains[rng.integers(n, size=n)].mean() for _ in range(2000)] if n else [np.nan]
    wins, losses = int(np.sum(top > second)), int(np.sum(top < second))
    return {
        "scenes": n,
        "top1_rate": float(top.mean()) if n else None,
        "rank2_rate": float(second.mean()) if n else None,
        "rank3_rate": float(third.mean()) if n else None,
        "random_rate": float(rand.mean()) if n else None,
        "best_possible_rate": float(best.mean()) if n else None,
        "best_possible_gain_over_random": float((best - rand).mean()) if n else None,
        "top1_gain_over_random": float(gains.mean()) if n else None,
        "top1_gain_over_random_ci": [float(np.percentile(boot, 2.5)), float(np.percentile(boot, 97.5))],
        "top1_vs_rank2": {"wins": wins, "losses": losses, "sign_test_p": sign_test_p(wins, losses)},
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--data", required=True, help="a validation dataset folder (grasp-opt dataset --validation)")
    p.add_argument("--model", default=None, help="model JSON (default: the robot's shipped model)")
    p.add_argument("--per-scene", type=int, default=6, help="the random candidates per scene (the dataset's)")
    p.add_argument(
        "--label", choices=("auto", "robust", "lift"), default="auto", help="the label (auto: robust where known)"
    )
    p.add_argument("--out", required=True)
    args = p.parse_args(argv)
    from grasp_opt import GraspModel
    from grasp_opt.score.datasets import dataset_info, default_label, grasp_labels, load_dataset
    from grasp_opt.score.evaluation import image_log_prob
    from grasp_opt.score.model import default_model_path

    data = load_dataset(args.data)
    if data["split"] != "validation":
        p.error(f"{args.data} is a {data['split']} dataset: the ranking is measured on held-out validation scenes")
    robot = str(data["robot"])
    model = GraspModel.load(args.model or default_model_path(robot))
    score = model.grasp_score.log_prob(data["features"]) + model.image_weight * image_log_prob(
        model.image_classifier, data["image_features"]
    )
    label = default_label(data) if args.label == "auto" else args.label
    y = grasp_labels(data, label)
    figures = ranking_figures(score, y, np.asarray(data["scene_seed"]), args.per_scene)
    info = dataset_info(args.data)
    seeds = sorted({int(s) for s in np.asarray(data["scene_seed"]).tolist()})
    payload = {
        "benchmark": "score_ranking",
        "provenance": {
            **run_state(),
            "split": "validation",
            "seeds": seeds,
            "models": model_hashes(robot, args.model),
            "dataset": {"folder": str(args.data), "config": info.get("config", {})},
            "label": f"floating-hand {label}, as labelled",
        },
        "robot": robot,
        "per_scene": args.per_scene,
        "classes": sorted(set(np.asarray(data["object_class"]).tolist())),
        **figures,
        "environment": environment(),
    }
    write_json(payload, Path(args.out))
    print({k: payload[k] for k in ("scenes", "top1_rate", "rank2_rate", "rank3_rate", "random_rate")})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
