"""Does the image say more about a grasp where its fingertips land, and about the object's image around it, than
where its hand centre does? The image classifier refitted on them too, measured within scenes on validation.

    python -m benchmarks.image_at_fingertips --data data/wam_barrett_train --validation data/wam_barrett_val \\
        --out results/image_at_fingertips_wam_barrett.json

The shipped image term reads the image features (:mod:`grasp_opt.score.image_features`, the current version) at
the pixel of the hand centre alone, so it cannot tell two grasps about one centre apart. Here each labelled grasp
(theta and its hand pose, from the dataset's shards; their stored colour image) also gets the version's context
maps (the 15 after the filter bank: distances to edges, foreground and gradient at several scales) at the
pixels of its fingertips (world positions by forward kinematics at theta; their mean, least and largest over
the fingertips) and of its closing point (on the approach axis, at the fingertips' mean depth along it); and the
moments of the foreground about the hand centre's pixel in the frame of the hand's closing axis as the image
shows it (:func:`object_moments`, in windows of :data:`MOMENT_RADII_PX`), with the fingertips' separation in
the image (:func:`pose_image_features`): where the object's image lies from the centre, and whether the fingers
close across its narrow extent or along its long one. Each
feature set (:data:`FEATURE_SETS`) is fitted as the shipped classifier is
(:func:`grasp_opt.score.training.fit_logistic`, within scenes, C by scene-grouped cross-validation on the
training data) and measured on the validation scenes: its own within-scene AUC, and that of the product with the
shipped grasp score, log P_R + w log P_I, at each weight of :data:`WEIGHTS` and with the weight cross-fitted
(:func:`grasp_opt.score.evaluation.cross_fitted_within_scene_auc`). The label is the dataset's (``robust``
where every grasp holds it). Nothing is shipped: the planner keeps its model.
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import numpy as np

from benchmarks._common import environment, model_hashes, run_state, write_json

__all__ = [
    "FEATURE_SETS",
    "MOMENT_RADII_PX",
    "WEIGHTS",
    "closing_points",
    "fingertip_statistics",
    "main",
    "object_moments",
    "pose_image_features",
]

#: The feature sets compared: each a tuple of the blocks :func:`pose_image_features` returns.
FEATURE_SETS = {
    "hand centre (shipped)": ("centre",),
    "hand centre + fingertips + closing point": ("centre", "tips_mean", "tips_min", "tips_max", "closing_point"),
    "hand centre + object moments": ("centre", "object_moments"),
    "hand centre + fingertips + closing point + object moments": (
        "centre",
        "tips_mean",
        "tips_min",
        "tips_max",
        "closing_point",
        "object_moments",
    ),
}
#: The window radii (base pixels, :data:`grasp_opt.score.image_features.BASE_WIDTH` wide) of :func:`object_moments`.
MOMENT_RADII_PX = (6, 12, 24)
#: The context map the moments weigh: ``fg_g1``, the colour distance from the border's median colour, sigma 1 px.
FOREGROUND_MAP = "fg_g1"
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


def object_moments(
    foreground: np.ndarray, centre_px: np.ndarray, direction_px: np.ndarray, radius: float, level: float
) -> np.ndarray:
    """The moments of a foreground map ``(h, w)`` about a pixel: 8 values, in the frame of a unit image direction.

    ``centre_px`` is ``(column, row)`` on the map's grid; ``direction_px`` a unit ``(column, row)`` direction (the
    hand's closing axis as the image shows it). The pixels within ``radius`` (a square window) weigh
    ``max(foreground - level, 0)``. Returned: log(1 + the total weight); the weighted centroid's offset along
    and across the direction and their absolute values (in ``radius`` units); the weighted standard deviations
    along and across it (``radius`` units); and cos^2 of the angle from the direction to the weights' major axis
    (1: the object's image is long along the closing axis; 0: the fingers close across its narrow extent).
    Zeros where nothing in the window weighs; NaN where the window misses the map."""
    h, w = foreground.shape
    cu, cv = float(centre_px[0]), float(centre_px[1])
    u0, u1 = int(max(0, np.floor(cu - radius))), int(min(w, np.ceil(cu + radius) + 1))
    v0, v1 = int(max(0, np.floor(cv - radius))), int(min(h, np.ceil(cv + radius) + 1))
    if u1 <= u0 or v1 <= v0:
        return np.full(8, np.nan)
    vv, uu = np.mgrid[v0:v1, u0:u1]
    weight = np.clip(foreground[v0:v1, u0:u1] - level, 0.0, None)
    mass = float(weight.sum())
    if mass <= 1e-12:
        return np.zeros(8)
    du, dv = uu - cu, vv - cv
    along = du * direction_px[0] + dv * direction_px[1]
    across = -du * direction_px[1] + dv * direction_px[0]
    m_a, m_b = float((weight * along).sum() / mass), float((weight * across).sum() / mass)
    var_a = float((weight * (along - m_a) ** 2).sum() / mass)
    var_b = float((weight * (across - m_b) ** 2).sum() / mass)
    cov = float((weight * (along - m_a) * (across - m_b)).sum() / mass)
    angle = 0.5 * np.arctan2(2.0 * cov, var_a - var_b)  # the major axis, from the direction
    return np.array(
        [
            np.log1p(mass),
            m_a / radius,
            m_b / radius,
            abs(m_a) / radius,
            abs(m_b) / radius,
            np.sqrt(var_a) / radius,
            np.sqrt(var_b) / radius,
            np.cos(angle) ** 2,
        ]
    )


def _moment_block(term, T: np.ndarray, tips: np.ndarray) -> np.ndarray:
    """``(N, 1 + 9 len(MOMENT_RADII_PX))``: log(1 + the fingertips' separation in base pixels: the mean of each
    side's fingertips along the closing axis), then per radius :func:`object_moments` and the separation over
    ``radius`` x the std along the closing axis; NaN rows for a centre outside the image."""
    from grasp_opt.score.image_features import image_feature_names

    foreground = term.maps[image_feature_names().index(FOREGROUND_MAP)]
    level = float(np.median(foreground))
    h, w = foreground.shape
    scale = np.array([w / term.shape[1], h / term.shape[0]])
    centre, closing = T[:, :3, 3], T[:, :3, 1]
    side = np.einsum("nkj,nj->nk", tips - centre[:, None], closing)
    pos = np.where(side[..., None] > 0, tips, np.nan)
    neg = np.where(side[..., None] <= 0, tips, np.nan)
    with warnings.catch_warnings():  # a side without a fingertip: its mean is NaN, replaced below
        warnings.simplefilter("ignore", RuntimeWarning)
        a, b = np.nanmean(pos, 1), np.nanmean(neg, 1)
    one_sided = ~(np.isfinite(a).all(1) & np.isfinite(b).all(1))
    a[one_sided], b[one_sided] = tips[one_sided, 0], tips[one_sided, -1]
    uv_c, ok = term.pixels(centre)
    uv_e, _ = term.pixels(centre + 0.03 * closing)
    uv_a, _ = term.pixels(a)
    uv_b, _ = term.pixels(b)
    out = np.full((len(T), 1 + 9 * len(MOMENT_RADII_PX)), np.nan)
    for i in np.flatnonzero(ok):
        d = (uv_e[i] - uv_c[i]) * scale
        if np.linalg.norm(d) < 1e-9:
            continue
        d /= np.linalg.norm(d)
        separation = float(np.linalg.norm((uv_a[i] - uv_b[i]) * scale))
        out[i, 0] = np.log1p(separation)
        for j, radius in enumerate(MOMENT_RADII_PX):
            m = object_moments(foreground, uv_c[i] * scale, d, radius, level)
            out[i, 1 + 9 * j : 9 + 9 * j] = m
            out[i, 9 + 9 * j] = separation / radius / max(m[5], 1e-3)
    return out


def pose_image_features(robot, shard: dict) -> dict[str, np.ndarray]:
    """The blocks of :data:`FEATURE_SETS` for one shard (one scene; needs its stored colour image): ``centre``
    (every image feature at the hand centre, as the planner's image term reads them), the context maps' fingertip
    statistics (:func:`fingertip_statistics`), ``closing_point`` (the context maps at :func:`closing_points`) and
    ``object_moments`` (the foreground's moments about the hand centre along its closing axis, module docstring)."""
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
        "object_moments": _moment_block(term, T, tips),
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
            **run_state(),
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
