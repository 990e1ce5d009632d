"""Labelled-grasp datasets on disk, read with grasp_opt alone (training needs no simulator).

A dataset is a folder: ``dataset.json`` (``{"config": {..., "robot": NAME}, "split": "training" |
"validation"}``) and one ``shard_<seed>.npz`` per labelled scene, written atomically (:func:`write_shard`).
A shard holds, per grasp (rows aligned): ``features`` (psi), ``image_features`` (at the hand centre's pixel),
``theta``, ``transform_hand_to_world``, ``success``, ``strict``, ``lift``, ``reason``, ``arm_success``,
``object_class``, ``size_class``, ``scene_seed``; and per scene (:data:`PER_SCENE_KEYS`): ``feasible``, the
depth image ``depth`` (m) with its ``K``, ``transform_camera_to_world`` and ``transform_base_to_world`` (the
robot's base), so that the features can be recomputed with the current code (:func:`load_dataset`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from grasp_opt.errors import DatasetError
from grasp_opt.perception.cloud import PreparedCloud
from grasp_opt.perception.observation import Observation
from grasp_opt.score.features import robot_features
from kinematics import load_robot

__all__ = ["PER_SCENE_KEYS", "dataset_info", "load_dataset", "shard_path", "write_shard"]

PER_SCENE_KEYS = ("feasible", "depth", "K", "transform_camera_to_world", "transform_base_to_world")


def shard_path(folder, scene_seed: int) -> Path:
    """Where the shard of scene ``scene_seed`` lives in a dataset folder."""
    return Path(folder) / f"shard_{int(scene_seed):06d}.npz"


def write_shard(folder, scene_seed: int, arrays: dict[str, np.ndarray]) -> Path:
    """Write one scene's shard atomically (a temporary file renamed into place); returns its path."""
    path = shard_path(folder, scene_seed)
    tmp = path.with_name(path.stem + ".tmp.npz")
    np.savez(tmp, **arrays)
    tmp.replace(path)
    return path


def dataset_info(folder) -> dict:
    """The folder's ``dataset.json`` (config and split)."""
    meta = Path(folder) / "dataset.json"
    if not meta.is_file():
        raise DatasetError(f"{folder}: no dataset.json (not a dataset folder; make one with `grasp-opt dataset`)")
    try:
        info = json.loads(meta.read_text())
        info["config"]["robot"]
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise DatasetError(f"{meta}: malformed dataset description ({exc!r})") from exc
    info.setdefault("split", "training")
    return info


def load_dataset(folder, recompute_features: bool = True) -> dict:
    """Concatenate every shard of a dataset folder into arrays (plus ``split``).

    With ``recompute_features`` the features are computed anew from each shard's stored depth image and
    grasps, through the planner's pipeline (:class:`grasp_opt.perception.cloud.PreparedCloud`) and this code's feature
    definition, so a model never trains on features of another version.
    """
    folder = Path(folder)
    info = dataset_info(folder)
    shards = sorted(s for s in folder.glob("shard_*.npz") if ".tmp" not in s.name)
    if not shards:
        raise DatasetError(f"{folder}: no shard_*.npz files (run grasp-opt dataset first)")
    parts = []
    for s in shards:
        try:
            parts.append(dict(np.load(s)))
        except (OSError, ValueError) as exc:
            raise DatasetError(f"{s}: unreadable shard ({exc}); delete it and rerun grasp-opt dataset") from exc
    if recompute_features:
        robot = load_robot(info["config"]["robot"])
        for p in parts:
            if len(p["theta"]) == 0:
                continue
            robot.set_base(p["transform_base_to_world"])
            obs = Observation.from_depth(p["depth"].astype(np.float64), p["K"], p["transform_camera_to_world"])
            p["features"] = robot_features(robot, PreparedCloud.from_observation(obs).index, p["theta"])
    keys = [k for k in parts[0] if k not in PER_SCENE_KEYS]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    out["split"] = info["split"]
    out["robot"] = info["config"]["robot"]
    return out
