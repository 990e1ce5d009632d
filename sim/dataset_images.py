"""``grasp-opt add-images``: the colour image added to shards written before shards stored it.

A shard of :mod:`sim.dataset` holds the scene's depth image, so the 3-D features can be recomputed when their
definition changes; since shards store the colour image too (:func:`grasp_opt.reduced_rgb`), the image features
can be as well (:func:`grasp_opt.load_dataset`). For an older shard, :func:`add_images` rebuilds its scene
exactly as the labelling built it (the same scene seed, object class and sensor seed), checks that the rendered
depth image equals the stored one bit for bit (float32, NaN holes included), and rewrites the shard atomically
with the colour image, its intrinsics and pose added; nothing else in the shard changes. Shards that hold an
image already are left as they are, so a rerun after an interruption continues where it stopped.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from sim.errors import SimError

__all__ = ["add_images"]


def add_images(folder, progress: Callable[[str], None] | None = print, every: int = 100) -> dict:
    """Add the colour image to every shard of the dataset ``folder`` that lacks one (module docstring).

    Returns counts: ``added``, ``had_image``, ``empty`` (shards of a scene with no grasp also get theirs).
    Raises :class:`SimError` naming the shard when its scene no longer renders the stored depth image (the
    simulator or the scene generator changed since it was labelled: relabel that folder instead).
    """
    from grasp_opt import reduced_rgb, shard_files, write_shard
    from sim.dataset import scene_episode

    folder = Path(folder)
    meta = folder / "dataset.json"
    try:
        cfg = json.loads(meta.read_text())["config"]
        cfg["robot"], cfg["classes"]
    except (OSError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise SimError(f"{meta}: not a dataset description written by grasp-opt dataset ({exc!r})") from exc
    shards = shard_files(folder)
    if not shards:
        raise SimError(f"{folder}: no shard_*.npz files (nothing to add images to)")
    counts = {"added": 0, "had_image": 0, "empty": 0}
    for k, path in enumerate(shards):
        shard = dict(np.load(path))
        if "rgb" in shard:
            counts["had_image"] += 1
            continue
        scene_seed = int(path.stem.split("_")[1])
        ep, cls, _ = scene_episode(
            cfg["robot"], cfg.get("seed", 0), tuple(cfg["classes"]), scene_seed, cfg.get("kind", "single")
        )
        stored = shard.get("object_class")
        if stored is not None and len(stored) and str(stored[0]) != cls:
            raise SimError(f"{path}: labelled with class {stored[0]!r}, the scene seed now draws {cls!r}; relabel")
        obs = ep.observation
        if not np.array_equal(obs.depth.astype(np.float32), shard["depth"], equal_nan=True):
            raise SimError(
                f"{path}: the scene renders another depth image than the stored one (the simulator or the scenes "
                "changed since it was labelled); its image cannot be added: relabel the folder"
            )
        if obs.rgb is None or obs.rgb_K is None:
            raise SimError(f"{path}: the scene's observation has no colour image to add")
        shard["rgb"], shard["rgb_K"] = reduced_rgb(obs.rgb, obs.rgb_K)
        shard["transform_rgb_camera_to_world"] = obs.transform_rgb_camera_to_world
        write_shard(folder, scene_seed, shard)
        counts["added"] += 1
        counts["empty"] += int(len(shard["success"]) == 0)
        if progress is not None and (k + 1) % every == 0:
            progress(f"{folder}: {k + 1}/{len(shards)} shards ({counts['added']} images added)")
    return counts
