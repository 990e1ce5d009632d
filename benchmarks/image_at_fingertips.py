"""Does the image say more about a grasp where its fingertips land than where its hand centre does? The image
classifier refitted on the image at the projected fingertips too, measured within scenes on validation.

    python -m benchmarks.image_at_fingertips --data data/wam_barrett_train --validation data/wam_barrett_val \\
        --out results/image_at_fingertips_wam_barrett.json

The shipped image term reads the image features (:mod:`grasp_opt.score.image_features`, the current version) at
the pixel of the hand centre alone, so it cannot tell two grasps about one centre apart. Here each labelled grasp
(theta and its hand pose, from the dataset's shards; their stored colour image) also gets the version's context
maps (the 15 after the filter bank: distances to edges, foreground and gradient at several scales) at the
pixels of its fingertips (world positions by forward kinematics at theta; their mean, least and largest over
the fingertips) and of its closing point (on the approach axis, at the fingertips' mean depth along it). Each
feature set (:data:`FEATURE_SETS`) is fitted as the shipped classifier is
(:func:`grasp_opt.score.training.fit_logistic`, within scenes, C by scene-grouped cross-validation on the
training data) and measured on the validation scenes: its own within-scene AUC, and that of the product with the
shipped grasp score, log P_R + w log P_I, at each weight of :data:`WEIGHTS` and with the weight cross-fitted
(:func:`grasp_opt.score.evaluation.cross_fitted_within_scene_auc`). The label is the dataset's (``robust``
where every grasp holds it). Nothing is shipped: the planner keeps its model.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from benchmarks._common import environment, git_state, model_hashes, write_json

__all__ = ["FEATURE_SETS", "WEIGHTS", "closing_points", "fingertip_statistics", "main", "pose_image_features"]

#: The feature sets compared: each a tuple of the blocks :func:`pose_image_features` returns.
FEATURE_SETS = {
    "hand centre (shipped)": ("centre",),
    "hand centre + fingertips + closing point": ("centre", "tips_mean", "tips_min", "tips_max", "closing_point"),
}
#: The image weights of the product log P_R + w log P_I measured.
WEIGHTS = (0.0, 0.1, 0.2, 0.3, 0.5, 1.0)


def closing_points(transform_hand_to_world: np.ndarray, fingertips_world: np.ndarray) -> np.ndarray:
    """``(N, 3)`` points on each hand's approach axis (column 0 of ``transform_hand_to_world`` ``(N, 4, 4)``)
    from its centre, at the depth along it of its fingertips' mean (``fingertips_world`` ``(N, K, 3)``; m)."""
    T = np.asarray(transform_hand_to_world, dtype=np.float64)
    centre, approach = T[:, :3, 3], T[:, :3, 0]
    depth = np.einsum("ij,ij->i", np.asarray(fingertips_world, dtype=np.float64).mean(1) - centre, approach)
    return centre + depth[:, None] * approach


def fingertip_statistics(features: np.ndarray) -> dict[str, np.ndarray]:
    """The mean, least and largest over the fingertips (axis 1) of per-fingertip features ``(N, K, F)``, each
    ``(N, F)``; NaN where every fingertip of a grasp is outside the image."""
    f = np.asarray(features, dtype=np.float64)
    out = {"tips_mean": np.full(f.shape[::2], np.nan), "tips_min": np.full(f.shape[::2], np.nan)}
    out["tips_max"] = np.full(f.shape[::2], np.nan)
    seen = np.isfinite(f).all(2).any(1)
    if seen.any():
        g = f[seen]
        out["tips_mean"][seen] = np.nanmean(g, 1)
        out["tips_min"][seen] = np.nanmin(g, 1)
        out["tips_max"][seen] = np.nanmax(g, 1)
    return out


def pose_image_features(robot, shard: dict) -> dict[str, np.ndarray]:
    """The blocks of :data:`FEATURE_SETS` for one shard (one scene; needs its stored colour image): ``centre``
    (every image feature at the hand centre, as the planner's image term reads them), the context maps' fingertip
    statistics (:func:`fingertip_statistics`) and ``closing_point`` (the context maps at :func:`closing_points`)."""
    from grasp_opt.score.datasets import shard_observation
    from grasp_opt.score.image_features import image_feature_names
    from grasp_opt.score.image_term import ImageTerm

    context = slice(len(image_feature_names("filterbank-v1")), len(image_feature_names()))
    robot.set_base(shard["transform_base_to_world"])
    term = ImageTerm(shard_observation(shard), None)
    T = shard["transform_hand_to_world"]
    tips = np.array([robot.fingertip_positions(theta) for theta in shard["theta"]])
    n, k, _ = tips.shape
    at_tips = term.features(tips.reshape(-1, 3)).reshape(n, k, -1)[:, :, context]
    return {
        "centre": term.features(T[:, :3, 3]),
        **fingertip_statistics(at_tips),
        "closing_point": term.features(closing_points(T, tips))[:, context],
    }


def load_blocks(folder, robot, label: str) -> dict[str, np.ndarray]:
    """:func:`pose_image_features` of every shard of a dataset folder with a stored image and a grasp, rows
    concatenated, with ``y`` (the ``label``: ``robust`` or ``success``) and ``scene`` (each row's scene seed)."""
    from grasp_opt.score.datasets import shard_files

    parts = []
    for path in shard_files(folder):
        shard = dict(np.load(path))
        if len(shard["theta"]) == 0 or "rgb" not in shard:
            continue
        parts.append({**pose_image_features(robot, shard), "y": shard[label], "scene": shard["scene_seed"]})
    if not parts:
        raise SystemExit(f"{folder}: no shard with a grasp and a stored colour image (grasp-opt add-images)")
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--data", required=True, help="the training dataset folder (grasp-opt dataset)")
    p.add_argument("--validation", required=True, help="a validation dataset folder (grasp-opt dataset --validation)")
    p.add_argument("--out", required=True)
    args = p.parse_args(argv)
    from grasp_opt import GraspModel
    from grasp_opt.score.datasets import dataset_info, default_label, load_dataset
    from grasp_opt.score.evaluation import cross_fitted_within_scene_auc, mean_within_scene_auc
    from grasp_opt.score.model import default_model_path
    from grasp_opt.score.training import fit_logistic
    from kinematics import load_robot

    val = load_dataset(args.validation)
    if val["split"] != "validation":
        p.error(f"--validation {args.validation} is a {val['split']} dataset: measure on held-out validation scenes")
    if dataset_info(args.data).get("split", "training") != "training":
        p.error(f"--data {args.data} is not a training dataset")
    robot_name = str(val["robot"])
    label = default_label(val)
    column = "robust" if label == "robust" else "success"
    robot = load_robot(robot_name)
    train, held = load_blocks(args.data, robot, column), load_blocks(args.validation, robot, column)
    if not np.array_equal(held["scene"], val["scene_seed"]):
        raise SystemExit(f"{args.validation}: shards without a stored image; run grasp-opt add-images on it first")
    model = GraspModel.load(default_model_path(robot_name))
    log_p_cloud = model.grasp_score.log_prob(val["features"])
    sets = []
    for name, blocks in FEATURE_SETS.items():
        X, V = (np.hstack([d[b] for b in blocks]) for d in (train, held))
        ok, vok = np.isfinite(X).all(1), np.isfinite(V).all(1)
        names = [f"{b}_{i}" for b in blocks for i in range(train[b].shape[1])]
        fitted, summary = fit_logistic(
            X[ok], train["y"][ok], names, "image-at-fingertips-probe", 0, name, train["scene"][ok], within_scene=True
        )
        y, scene = held["y"][vok], held["scene"][vok]
        log_p_image = fitted.log_prob(V[vok])
        product = {str(w): mean_within_scene_auc(log_p_cloud[vok] + w * log_p_image, y, scene) for w in WEIGHTS}
        sets.append(
            {
                "features": name,
                "blocks": list(blocks),
                "n_features": len(names),
                "training_grasps": int(ok.sum()),
                "C": summary["C"],
                "cv_within_scene_auc": summary["cv_within_scene_auc"],
                "validation_grasps": int(vok.sum()),
                "image_within_scene_auc": mean_within_scene_auc(log_p_image, y, scene),
                "product_within_scene_auc": product,
                "product_cross_fitted": cross_fitted_within_scene_auc(log_p_cloud[vok], log_p_image, y, scene),
            }
        )
        print(f"{name}: image within-scene AUC {sets[-1]['image_within_scene_auc']:.3f}", flush=True)
    payload = {
        "benchmark": "image_at_fingertips",
        "provenance": {
            **git_state(),
            "split": "validation",
            "seeds": sorted({int(s) for s in held["scene"].tolist()}),
            "models": model_hashes(robot_name, None),
            "training": {"folder": str(args.data), "config": dataset_info(args.data).get("config", {})},
            "dataset": {"folder": str(args.validation), "config": dataset_info(args.validation).get("config", {})},
            "label": f"floating-hand {label}, as labelled",
        },
        "robot": robot_name,
        "sets": sets,
        "environment": environment(),
    }
    write_json(payload, Path(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
