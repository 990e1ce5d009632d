"""Labelled grasps from the harness: ``grasp-opt dataset``.

Each shard is one scene: an object of a training class (plates, bowls, rectangular blocks; novel classes
only with ``validation=True``, for held-out validation, never for fitting) on the table, observed with the
simulated sensors. Configurations are drawn by the planner's own sampler around the target's points
(candidates from the cloud), then ``per_scene`` of them, picked at random among the feasible ones, are
executed in the floating-hand harness; around each of the first two successes, ``explore_per_success``
perturbed copies (arm joints +-0.04 rad, hand dofs +-0.1) are executed too, so that the data holds good
grasps and their near misses alike, not only the failures random sampling mostly finds. Every
``arm_check_every``-th scene also runs its first grasp in arm mode (``arm_success``, NaN when not run).
Stored per grasp: the features psi, the image features at the hand centre's pixel (the image patch the
classifier needs), theta, the hand pose, and the outcome.

Shards are written atomically (``shard_<seed>.npz``); a rerun skips the shards that exist, so an
interrupted run loses only the scenes in flight. Scenes run in parallel over local processes.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from sim.errors import SimError
from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES

__all__ = ["DatasetConfig", "generate_dataset", "load_dataset"]


@dataclass(frozen=True)
class DatasetConfig:
    robot: str
    scenes: int
    per_scene: int = 6
    explore_per_success: int = 3
    classes: tuple[str, ...] = TRAINING_CLASSES
    validation: bool = False
    seed: int = 0
    sample_attempts: int = 120
    arm_check_every: int = 10
    workers: int = 2

    def validate(self) -> DatasetConfig:
        bad = [c for c in self.classes if c not in TRAINING_CLASSES + NOVEL_CLASSES]
        if bad:
            raise SimError(f"unknown classes {bad}; training classes: {TRAINING_CLASSES}")
        test = [c for c in self.classes if c not in TRAINING_CLASSES]
        if test and not self.validation:
            raise SimError(
                f"refusing to label test classes {test} for training: the models learn from plates, bowls and blocks "
                "only (the paper's protocol). Pass --validation to write held-out validation data instead"
            )
        if self.scenes < 1 or self.per_scene < 1:
            raise SimError("scenes and per_scene must be positive")
        return self


_ROBOTS: dict = {}


def _label_scene(args) -> dict:
    cfg_dict, scene_seed, out_dir = args
    cfg = DatasetConfig(**cfg_dict)
    import sim  # noqa: F401  (sets MUJOCO_GL in the worker)
    from grasp_opt.candidates import ImageTerm, select_candidates
    from grasp_opt.cloud import prepare_cloud
    from grasp_opt.image_features import image_feature_names
    from grasp_opt.planner import clearance_checker
    from grasp_opt.sampler import sample_configurations
    from kinematics import load_robot
    from sim.harness import run_trial
    from sim.scene import make_scene

    if cfg.robot not in _ROBOTS:
        _ROBOTS[cfg.robot] = load_robot(cfg.robot)
    rng = np.random.default_rng([cfg.seed, scene_seed])
    cls = cfg.classes[int(rng.integers(len(cfg.classes)))]
    scene = make_scene("single", _ROBOTS[cfg.robot], seed=scene_seed, object_class=cls)
    robot = scene.robot
    obs, truth = scene.observe(seed=scene_seed)
    prepared = prepare_cloud(obs)  # the planner's own pipeline and collision rules
    index = prepared.index
    checker = clearance_checker(robot, prepared.points)
    image = ImageTerm(obs, None)
    cands = select_candidates(obs, index, image, 10, rng, points=prepared.points, support_z=prepared.support_z)
    samples = sample_configurations(robot, index, checker, cands, cfg.sample_attempts, rng)
    n = min(cfg.per_scene, len(samples))
    pick = rng.choice(len(samples), n, replace=False) if n else np.zeros(0, int)
    thetas = [samples.theta[s] for s in pick]
    outcomes = []
    for th in thetas:
        outcomes.append(run_trial(scene, th, mode="floating"))
    # sample around the good grasps too: perturbed copies of each success (balance the labels)
    for j in [j for j, o in enumerate(outcomes) if o.success][:2]:
        for _ in range(cfg.explore_per_success):
            th = thetas[j].copy()
            th[: robot.n_arm] += rng.normal(scale=0.04, size=robot.n_arm)
            th[robot.n_arm :] += rng.normal(scale=0.1, size=robot.dof - robot.n_arm)
            th = robot.limits.clip(th)
            thetas.append(th)
            outcomes.append(run_trial(scene, th, mode="floating"))
    n = len(thetas)
    theta = np.array(thetas).reshape(n, robot.dof)
    T = np.array([robot.hand_pose(th) for th in theta]).reshape(n, 4, 4)
    F = shard_features(robot, index, theta)
    IF = image.features(T[:, :3, 3]) if n else np.zeros((0, len(image_feature_names())))
    arm = np.full(n, np.nan)
    if n and scene_seed % cfg.arm_check_every == 0:
        arm[0] = float(run_trial(scene, theta[0], mode="arm").success)
    rows = {
        "success": [o.success for o in outcomes],
        "strict": [o.strict_success for o in outcomes],
        "lift": [o.lift_height for o in outcomes],
        "reason": [o.failure_reason or "" for o in outcomes],
    }
    shard = {
        "features": F,
        "image_features": IF,
        "theta": theta,
        "transform_hand_to_world": T,
        "success": np.array(rows["success"], bool),
        "strict": np.array(rows["strict"], bool),
        "lift": np.array(rows["lift"], float),
        "reason": np.array(rows["reason"], dtype="U24"),
        "arm_success": arm,
        "object_class": np.array([cls] * n, dtype="U24"),
        "size_class": np.array([scene.objects[0].spec.size_class] * n, dtype="U8"),
        "scene_seed": np.full(n, scene_seed),
        "feasible": np.array(len(samples)),
        # what train needs to recompute the features when their definition changes
        "depth": obs.depth.astype(np.float32),
        "K": obs.K,
        "transform_camera_to_world": obs.transform_camera_to_world,
        "transform_base_to_world": robot.transform_base_to_world,
    }
    path = Path(out_dir) / f"shard_{scene_seed:06d}.npz"
    tmp = path.with_name(path.stem + ".tmp.npz")
    np.savez(tmp, **shard)
    tmp.replace(path)
    return {"seed": scene_seed, "n": n, "successes": int(shard["success"].sum())}


def shard_features(robot, index, theta: np.ndarray) -> np.ndarray:
    """The features psi of configurations ``theta`` ``(n, dof)`` of ``robot`` (base placed) on a cloud index."""
    from grasp_opt.features import HandGeometry, compute_features, feature_names

    n = len(theta)
    if n == 0:
        return np.zeros((0, len(feature_names(len(robot.metadata.closing_directions)))))
    T = np.array([robot.hand_pose(th) for th in theta]).reshape(n, 4, 4)
    dirs = np.array([robot.closing_directions(th) for th in theta]).reshape(n, -1, 3)
    tips = np.array([robot.fingertip_positions(th) for th in theta]).reshape(n, -1, 3)
    return compute_features(index, T[:, :3, 3], T[:, :3, :3], dirs, HandGeometry.from_robot(robot), tips)


def generate_dataset(cfg: DatasetConfig, out_dir, progress=None) -> dict:
    """Label ``cfg.scenes`` scenes into ``out_dir`` (resumable); returns a summary. Progress goes to
    ``progress`` (default: standard error)."""
    cfg = cfg.validate()
    progress = progress or sys.stderr
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta_path = out / "dataset.json"
    meta = {"config": asdict(cfg), "split": "validation" if cfg.validation else "training"}
    if meta_path.is_file():
        old = json.loads(meta_path.read_text())
        if old["config"]["robot"] != cfg.robot or old["split"] != meta["split"]:
            raise SimError(f"{out} holds a {old['split']} dataset for {old['config']['robot']}: use another folder")
    meta_path.write_text(json.dumps(meta, indent=1))
    base = 1_000_000 if cfg.validation else 0  # validation scenes never share seeds with training scenes
    seeds = [base + cfg.seed * 100_000 + k for k in range(cfg.scenes)]
    todo = [s for s in seeds if not (out / f"shard_{s:06d}.npz").is_file()]
    done = len(seeds) - len(todo)
    t0 = time.time()
    trials = successes = 0
    args = [(asdict(cfg), s, str(out)) for s in todo]
    workers = max(1, min(cfg.workers, os.cpu_count() or 1))
    if workers == 1:
        results = map(_label_scene, args)
        pool = None
    else:
        pool = get_context("spawn").Pool(workers)
        results = pool.imap_unordered(_label_scene, args)
    try:
        for r in results:
            done += 1
            trials += r["n"]
            successes += r["successes"]
            rate = (time.time() - t0) / max(1, done - (len(seeds) - len(todo)))
            print(
                f"[dataset] {done}/{len(seeds)} scenes, {trials} new trials ({successes} successes), "
                f"{rate:.1f} s/scene, eta {rate * (len(seeds) - done):.0f} s",
                file=progress,
                flush=True,
            )
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    data = load_dataset(out)
    return {"scenes": len(seeds), "trials": int(len(data["success"])), "successes": int(data["success"].sum())}


PER_SCENE_KEYS = ("feasible", "depth", "K", "transform_camera_to_world", "transform_base_to_world")


def load_dataset(folder, recompute_features: bool = True) -> dict:
    """Concatenate every shard of a dataset folder into arrays.

    With ``recompute_features`` the features are computed anew from each shard's stored depth image and
    grasps, through the planner's pipeline (:func:`grasp_opt.cloud.prepare_cloud`) and this code's feature
    definition, so a model never trains on features of another version.
    """
    from grasp_opt.cloud import prepare_cloud
    from grasp_opt.observation import Observation
    from kinematics import load_robot

    folder = Path(folder)
    shards = sorted(folder.glob("shard_*.npz"))
    shards = [s for s in shards if ".tmp" not in s.name]
    if not shards:
        raise SimError(f"{folder}: no shard_*.npz files (run grasp-opt dataset first)")
    parts = [dict(np.load(s)) for s in shards]
    meta_file = folder / "dataset.json"
    if recompute_features and meta_file.is_file():
        robot = load_robot(json.loads(meta_file.read_text())["config"]["robot"])
        for p in parts:
            if len(p["theta"]) == 0:
                continue
            robot.set_base(p["transform_base_to_world"])
            obs = Observation.from_depth(p["depth"].astype(np.float64), p["K"], p["transform_camera_to_world"])
            p["features"] = shard_features(robot, prepare_cloud(obs).index, p["theta"])
    keys = [k for k in parts[0] if k not in PER_SCENE_KEYS]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    meta = folder / "dataset.json"
    out["split"] = json.loads(meta.read_text())["split"] if meta.is_file() else "training"
    return out
