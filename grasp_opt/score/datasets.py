"""Labelled-grasp datasets on disk, read with grasp_opt alone (training needs no simulator).

A dataset is a folder: ``dataset.json`` (``{"config": {..., "robot": NAME}, "split": "training" |
"validation"}``) and one ``shard_<seed>.npz`` per labelled scene, written atomically (:func:`write_shard`).
A shard holds, per grasp (rows aligned): ``features`` (psi), ``image_features`` (at the hand centre's pixel),
``theta``, ``transform_hand_to_world``, ``success`` (lifted and held: the ``lift`` label), ``robust`` (lifted,
held and held through the 6-direction 1 g disturbance: the ``robust`` label), ``strict``, ``lift`` (m),
``reason``, ``arm_success``, ``source`` (how the grasp was chosen, :data:`GRASP_SOURCES`), ``object_class``,
``size_class``, ``scene_seed``; and per scene (:data:`PER_SCENE_KEYS`): ``shard_version``
(:data:`SHARD_VERSION`), ``judge_version`` (the harness judge's), ``feasible``, the depth image ``depth`` (m)
with its ``K``, ``transform_camera_to_world`` and ``transform_base_to_world`` (the robot's base), so that the
features can be recomputed with the current code (:func:`load_dataset`), and, in shards written since it was
stored, the colour image ``rgb`` (uint8, the observation's reduced by :data:`RGB_REDUCTION` by area averaging)
with its intrinsics ``rgb_K`` (scaled to it) and ``transform_rgb_camera_to_world``, for image features that need
more than the stored ones at the hand centre (:func:`reduced_rgb`). Shards without it read as before.

Shards of version 1 (no ``shard_version``) hold no ``robust`` and no ``source``: :func:`load_dataset` gives their
rows ``robust`` False with ``robust_known`` False and ``source`` ``"unknown"``, and :func:`grasp_labels` refuses
to train on the robust label where any row lacks it (the message names the shards and the fix).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from grasp_opt.errors import DatasetError
from grasp_opt.perception.cloud import PreparedCloud
from grasp_opt.perception.observation import Observation
from grasp_opt.score.features import robot_features
from grasp_opt.score.image_features import image_feature_names
from grasp_opt.score.image_term import ImageTerm
from kinematics import load_robot

__all__ = [
    "GRASP_SOURCES",
    "LABELS",
    "PER_SCENE_KEYS",
    "RGB_REDUCTION",
    "reduced_rgb",
    "SHARD_VERSION",
    "dataset_info",
    "default_label",
    "grasp_labels",
    "load_dataset",
    "load_datasets",
    "shard_files",
    "shard_observation",
    "shard_path",
    "write_shard",
]

#: The shard format written now: 2 adds ``robust``, ``source``, ``shard_version`` and ``judge_version``.
SHARD_VERSION = 2
PER_SCENE_KEYS = (
    "shard_version",
    "judge_version",
    "feasible",
    "depth",
    "K",
    "transform_camera_to_world",
    "transform_base_to_world",
    "rgb",
    "rgb_K",
    "transform_rgb_camera_to_world",
)
#: How a grasp was chosen for labelling: a random feasible one, a perturbed copy of a success, one of the
#: learned score's top rows, a refined row (``grasp-opt dataset --source planner``); ``unknown`` in version-1 shards.
GRASP_SOURCES = ("random", "explore", "score_top", "refined", "unknown")
#: The labels a model can be trained on: ``lift`` (``success``: lifted and held), ``robust`` (and held through
#: the disturbance).
LABELS = ("lift", "robust")


#: The factor by which a shard's colour image is reduced (640 x 480 -> 320 x 240), to keep shards small.
RGB_REDUCTION = 2


def reduced_rgb(rgb: np.ndarray, K: np.ndarray, factor: int = RGB_REDUCTION) -> tuple[np.ndarray, np.ndarray]:
    """``rgb`` (H, W, 3) uint8 reduced by ``factor`` (area averaging over ``factor`` x ``factor`` blocks; a ragged
    edge is cropped) and its intrinsics ``K`` (3 x 3) for the reduced pixel grid: a pixel centre ``u`` maps to
    ``(u + 0.5) / factor - 0.5``."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise DatasetError(f"rgb must be an (H, W, 3) uint8 image; got {rgb.dtype} {rgb.shape}")
    h, w = rgb.shape[0] // factor, rgb.shape[1] // factor
    blocks = rgb[: h * factor, : w * factor].reshape(h, factor, w, factor, 3).astype(np.float64)
    small = np.round(blocks.mean(axis=(1, 3))).astype(np.uint8)
    Ks = np.array(K, dtype=np.float64, copy=True)
    Ks[0, 0] /= factor
    Ks[1, 1] /= factor
    Ks[0, 2] = (Ks[0, 2] + 0.5) / factor - 0.5
    Ks[1, 2] = (Ks[1, 2] + 0.5) / factor - 0.5
    return small, Ks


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


def shard_files(folder) -> list[Path]:
    """The finished shards of a dataset folder, in scene order (a labelling's ``.tmp`` files left out)."""
    return sorted(s for s in Path(folder).glob("shard_*.npz") if ".tmp" not in s.name)


def shard_observation(shard: dict) -> Observation:
    """The observation a shard's scene was labelled from: its depth image, intrinsics and camera pose, with its
    stored (reduced) colour image, intrinsics and pose where the shard holds one."""
    rgb = {}
    if "rgb" in shard:
        rgb = {
            "rgb": shard["rgb"],
            "rgb_K": shard["rgb_K"],
            "transform_rgb_camera_to_world": shard["transform_rgb_camera_to_world"],
        }
    return Observation.from_depth(
        shard["depth"].astype(np.float64), shard["K"], shard["transform_camera_to_world"], **rgb
    )


def load_dataset(folder, recompute_features: bool = True) -> dict:
    """Concatenate every shard of a dataset folder into arrays (plus ``split``).

    With ``recompute_features`` the features are computed anew from each shard's stored depth image and
    grasps, through the planner's pipeline (:class:`grasp_opt.perception.cloud.PreparedCloud`) and this code's feature
    definition, so a model never trains on features of another version; so are the image features at the hand
    centres, where the shard stores its colour image (:class:`grasp_opt.score.image_term.ImageTerm`). A shard
    without one keeps its stored image features, and the columns an older version lacks are NaN (rows a
    classifier of the current version does not train on).
    """
    folder = Path(folder)
    info = dataset_info(folder)
    shards = shard_files(folder)
    if not shards:
        raise DatasetError(f"{folder}: no shard_*.npz files (run grasp-opt dataset first)")
    parts = []
    without_robust = []
    for s in shards:
        try:
            p = dict(np.load(s))
        except (OSError, ValueError) as exc:
            raise DatasetError(f"{s}: unreadable shard ({exc}); delete it and rerun grasp-opt dataset") from exc
        version = int(p.get("shard_version", 1))
        if version > SHARD_VERSION:
            raise DatasetError(
                f"{s}: shard format {version}, newer than this code's {SHARD_VERSION}; update grasp-opt to read it"
            )
        n = len(p["success"])
        if version == 1:  # written before robust labels and sources were stored
            p["robust"] = np.zeros(n, bool)
            p["source"] = np.full(n, "unknown", dtype="U16")
            without_robust.append(str(s))
        p["robust_known"] = np.full(n, version >= 2)
        p.pop("shard_version", None)
        p.pop("judge_version", None)
        parts.append(p)
    n_image = len(image_feature_names())
    if recompute_features:
        robot = load_robot(info["config"]["robot"])
        for p in parts:
            if len(p["theta"]) == 0:
                continue
            robot.set_base(p["transform_base_to_world"])
            obs = shard_observation(p)  # with the stored image, the image features too (reduced: its own intrinsics)
            p["features"] = robot_features(robot, PreparedCloud.from_observation(obs).index, p["theta"])
            if obs.rgb is not None:
                p["image_features"] = ImageTerm(obs, None).features(p["transform_hand_to_world"][:, :3, 3])
    for p in parts:  # shards of an older image feature version without an image: its columns, the rest NaN
        width = p["image_features"].shape[1] if p["image_features"].ndim == 2 else 0
        if width < n_image:
            pad = np.full((len(p["success"]), n_image - width), np.nan)
            p["image_features"] = np.hstack([p["image_features"].reshape(len(p["success"]), width), pad])
    keys = [k for k in parts[0] if k not in PER_SCENE_KEYS]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    out["split"] = info["split"]
    out["robot"] = info["config"]["robot"]
    out["folders"] = [str(folder)]
    out["shards_without_robust"] = without_robust
    return out


def load_datasets(folders) -> dict:
    """Several dataset folders of one robot and one split read as one (:func:`load_dataset` each, rows
    concatenated): e.g. random labels and the planner-choice rounds (``grasp-opt dataset --source planner``).
    A scene labelled in two folders keeps one ``scene_seed``, so scene-grouped folds keep its rows together."""
    folders = [folders] if isinstance(folders, str | Path) else list(folders)
    if not folders:
        raise DatasetError("no dataset folder given")
    parts = [load_dataset(f) for f in folders]
    for f, p in zip(folders[1:], parts[1:], strict=True):
        for key in ("robot", "split"):
            if p[key] != parts[0][key]:
                raise DatasetError(
                    f"{f} is a {p['split']} dataset for {p['robot']}, {folders[0]} a {parts[0]['split']} dataset "
                    f"for {parts[0]['robot']}: datasets read together must share the robot and the split"
                )
    if len(parts) == 1:
        return parts[0]
    keys = [k for k, v in parts[0].items() if isinstance(v, np.ndarray)]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    out["split"], out["robot"] = parts[0]["split"], parts[0]["robot"]
    out["folders"] = [f for p in parts for f in p["folders"]]
    out["shards_without_robust"] = [s for p in parts for s in p["shards_without_robust"]]
    return out


def default_label(data: dict) -> str:
    """``"robust"`` where every row of ``data`` holds a robust label, else ``"lift"``."""
    known = data.get("robust_known")
    return "robust" if "robust" in data and (known is None or bool(np.all(known))) else "lift"


def grasp_labels(data: dict, label: str) -> np.ndarray:
    """The boolean labels ``label`` (:data:`LABELS`) of ``data``'s rows: ``lift`` is ``success``, ``robust`` the
    disturbance verdict. Refuses (:class:`DatasetError`) the robust label where rows lack it (version-1 shards)."""
    if label not in LABELS:
        raise DatasetError(f"unknown label {label!r}; one of {', '.join(LABELS)}")
    if label == "lift":
        return np.asarray(data["success"], bool)
    known = data.get("robust_known")
    if "robust" not in data or (known is not None and not np.all(known)):
        shards = data.get("shards_without_robust") or []
        n = len(data["success"]) if "robust" not in data else int(np.sum(~np.asarray(known, bool)))
        where = f" ({len(shards)} shards, e.g. {shards[0]})" if shards else ""
        raise DatasetError(
            f"{n} of {len(data['success'])} grasps have no robust label{where}: they were labelled before the "
            "disturbance verdict was stored. Relabel those scenes (delete the shards and rerun grasp-opt dataset "
            "on the folder) or train on the lift label (--label lift)"
        )
    return np.asarray(data["robust"], bool)
