"""Labelled grasps from the harness: ``grasp-opt dataset``.

Each scene is one :class:`~sim.episode.Episode`: an object of a training class (plates, bowls, rectangular
blocks; novel classes only with ``validation=True``, for held-out validation, never for fitting) on the
table, observed with the simulated sensors. The planner's public scoring step
(:meth:`grasp_opt.GraspPlanner.score`, candidates from the cloud, the planner's own sampler and collision
rules) gives the checked configurations. Which of them are executed in the harness (``mode``, floating hand
by default) is ``source``:

- ``"random"``: ``per_scene`` of them, picked at random among those the planner can plan a path for
  (``source`` ``random`` in the shard);
- ``"planner"``, the planner-choice rounds: where the planner with ``model`` goes. The configurations are
  those of ``method`` (``"paper"``: the sampler's, scored by ``model`` with the planner's own configuration, image
  candidates and term; ``"geometric"``: the rule's grasps, in the rule's order), and the ``top_k`` first (by
  :meth:`~grasp_opt.methods.family.ScoredGrasps.order`) that have a path are executed (``score_top``, planned as
  :meth:`~grasp_opt.GraspPlanner.plan` plans them), then the ``top_k`` first rows are refined
  (:func:`grasp_opt.refine.refine`, as ``paper_refined`` and ``geometric_refined`` do) and each accepted
  refinement that has a path is executed (``refined``). So the labels land where the method's choice and the
  refiner's land, and a model trained on them is corrected there.

The scenes are ``kind``: ``"single"``, one object of a training class on the table; ``"clutter_kitchen"``, the
kitchen scene kind with its other objects drawn from the training classes only (its target a plate or a bowl); or
``"clutter_terrain"``, the uneven ground with a block or a bowl the target (:data:`CLUTTER_TARGETS`) and the
other objects training classes. The clutter targets are found by the planner's segmenter; clutter is labelled
with ``source`` ``"planner"`` only, and a clutter dataset refuses scene seeds of Table 2's test scenes
(:data:`TEST_CLUTTER_SEEDS`).

Around each success
(the random ones first, then the perturbed copies that succeed, up to ``explore_successes`` in all),
``explore_per_success`` perturbed copies (arm joints +-``explore_arm_rad``, hand dofs +-``explore_hand``, normal)
are executed too (``explore``), so that the data holds good grasps and their near misses alike. Every
``arm_check_every``-th scene also runs its first grasp in arm mode (``arm_success``, NaN when not run), so the
data carries the agreement of floating and arm labels.
Stored per grasp (:mod:`grasp_opt.score.datasets` defines the shard format): the features psi, the image features
at the hand centre's pixel, theta, the hand pose, the outcome (``success``: lifted and held; ``robust``: and held
through the harness's 6-direction 1 g disturbance, :func:`sim.trial.disturb`) and how the grasp was chosen
(``source``: ``random``, ``explore``, ``score_top`` or ``refined``).

Shards are written atomically; each finished scene is appended to ``trials.jsonl`` in the folder (the one
trial-log mechanism, :class:`sim.trial_log.TrialLog`), and a rerun skips the scenes that are in the log and
have their shard, so an interrupted run loses only the scenes in flight. A Ctrl-C stops the workers at once
(:meth:`sim.dataset_engines.DatasetEngine.abort`), removes any shard left half-written (``shard_*.tmp.npz``, also
at the start of a run), prints one line saying how many scenes are labelled and how to resume, and raises
the KeyboardInterrupt on (``grasp-opt dataset`` exits with 130). A folder takes one run at a time: the run holds
``labelling.lock`` in it, a second run into the folder is refused while the first lives, and the lock of a run
that was killed outright is taken over. Scenes run in parallel over local processes
(the default) or on Ray (:mod:`sim.dataset_engines`).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from sim.dataset_engines import make_engine
from sim.errors import SimError
from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES
from sim.run_lock import hold_run_lock

__all__ = ["DatasetConfig", "generate_dataset", "label_scene"]

#: How the grasps of a scene are chosen (see the module docstring).
SOURCES = ("random", "planner")
#: The scene kinds a dataset labels (see the module docstring).
KINDS = ("single", "clutter_kitchen", "clutter_terrain")
#: A clutter dataset's target classes per kind: training classes only (the test terrain's tubes and rocks are not).
CLUTTER_TARGETS = {"clutter_kitchen": None, "clutter_terrain": ("block", "bowl")}
#: The methods whose rows source "planner" labels: the paper's sampler ranked by the model, or the rule's grasps.
PLANNER_METHODS = ("paper", "geometric")
#: Scene seeds a clutter dataset may not use: Table 2's test scenes (``benchmarks.table2.SEED_BASE``, 50,000 and
#: 60,000, with their offsets).
TEST_CLUTTER_SEEDS = range(50_000, 70_000)
PLAN_ATTEMPTS_PER_PICK = 4  # source "planner": the best top_k * this many rows are tried for the top_k paths
SCENES_PER_SEED = 100_000  # scene seeds of --seed s: base + s * SCENES_PER_SEED + k
SEED_BLOCKS = 10  # seeds 0..9 keep the training scenes below 1,000,000 and the validation ones below 2,000,000


@dataclass(frozen=True)
class DatasetConfig:
    robot: str
    scenes: int
    per_scene: int = 6
    explore_per_success: int = 5
    explore_successes: int = 4
    explore_arm_rad: float = 0.03  # [rad] std of the arm joints' perturbation around a success
    explore_hand: float = 0.1  # std of the hand dofs' perturbation (their units)
    classes: tuple[str, ...] = TRAINING_CLASSES
    validation: bool = False
    seed: int = 0
    sample_attempts: int = 120
    n_candidates: int = 10
    mode: str = "floating"
    arm_check_every: int = 3
    workers: int = 2
    source: str = "random"  # "random" | "planner" (module docstring)
    model: str = ""  # source "planner": the model JSON whose choices are labelled (from grasp-opt train)
    top_k: int = 3  # source "planner": the best rows with a path executed, and the best rows refined
    kind: str = "single"  # the scene kind (KINDS): one object on the table, or a kitchen of training classes
    method: str = "paper"  # source "planner": the method whose rows are labelled and refined (PLANNER_METHODS)

    def validate(self) -> DatasetConfig:
        bad = [c for c in self.classes if c not in TRAINING_CLASSES + NOVEL_CLASSES]
        if bad:
            raise SimError(f"unknown classes {bad}; training classes: {TRAINING_CLASSES}")
        test = [c for c in self.classes if c not in TRAINING_CLASSES]
        if test:
            raise SimError(
                f"refusing to label test classes {test}: the novel classes are the test split, never labelled to fit "
                "or to choose (benchmarks.splits). Training and validation data are training-class scenes "
                f"({', '.join(TRAINING_CLASSES)}); --validation labels held-out ones"
            )
        if self.scenes < 1 or self.per_scene < 1:
            raise SimError("scenes and per_scene must be positive")
        if not 0 <= self.seed < SEED_BLOCKS or self.scenes > SCENES_PER_SEED:
            raise SimError(
                f"seed must lie in 0..{SEED_BLOCKS - 1} and scenes be at most {SCENES_PER_SEED:,} (got seed "
                f"{self.seed}, {self.scenes} scenes): the scene seeds are base + seed * {SCENES_PER_SEED:,} + k, and "
                "larger ones would reach the validation scenes (from 1,000,000) or the benchmarks' (from 2,000,000)"
            )
        if self.arm_check_every < 1:
            raise SimError(f"arm_check_every must be >= 1 (1: every scene); got {self.arm_check_every}")
        if self.mode not in ("floating", "arm"):
            raise SimError(f"mode must be 'floating' or 'arm'; got {self.mode!r}")
        if isinstance(self.workers, bool) or not isinstance(self.workers, int) or self.workers < 1:
            raise SimError(f"workers must be a positive number of processes (1: in this process); got {self.workers!r}")
        if self.source not in SOURCES:
            raise SimError(f"source must be one of {', '.join(SOURCES)}; got {self.source!r}")
        if self.source == "random" and self.model:
            raise SimError(
                "a model is for --source planner (the planner's choices under that model); random grasps are "
                "chosen without one: drop --model, or add --source planner"
            )
        if self.source == "planner":
            self._check_model()
        if self.top_k < 1:
            raise SimError(f"top_k must be >= 1; got {self.top_k}")
        if self.kind not in KINDS:
            raise SimError(f"kind must be one of {', '.join(KINDS)}; got {self.kind!r}")
        if self.method not in PLANNER_METHODS:
            raise SimError(f"method must be one of {', '.join(PLANNER_METHODS)}; got {self.method!r}")
        if self.method != "paper" and self.source != "planner":
            raise SimError(f"--method {self.method} chooses the rows of --source planner; add --source planner")
        if self.kind != "single":
            if self.source == "random":
                raise SimError(f"a {self.kind} dataset labels the planner's choices: add --source planner")
            hit = [s for s in self.scene_seeds() if s in TEST_CLUTTER_SEEDS]
            if hit:
                raise SimError(
                    f"scene seeds {hit[0]}..{hit[-1]} are Table 2's test scenes (50,000-69,999): use another --seed "
                    "(its scenes are seed * 100,000 + k)"
                )
        return self

    def _check_model(self) -> None:
        from grasp_opt import GraspModel, ModelFileError

        if not self.model:
            raise SimError(
                "--source planner labels a model's choices: give the model (--model MODEL.json, from grasp-opt "
                "train; the shipped one is grasp_opt/models/<robot>.json)"
            )
        if not Path(self.model).is_file():
            raise SimError(f"model {self.model} not found: give the model JSON written by grasp-opt train")
        try:
            model = GraspModel.load(self.model)
        except ModelFileError as exc:
            raise SimError(f"model {self.model}: {exc}") from exc
        if Path(self.robot).name != model.robot and self.robot != model.robot:
            raise SimError(f"model {self.model} is {model.robot}'s, the dataset is for {self.robot}: use its own model")

    def scene_seeds(self) -> list[int]:
        base = 1_000_000 if self.validation else 0  # validation scenes never share seeds with training scenes
        return [base + self.seed * SCENES_PER_SEED + k for k in range(self.scenes)]


def scene_episode(robot: str, seed: int, classes, scene_seed: int, kind: str = "single"):
    """The episode of labelled scene ``scene_seed`` of a dataset of ``robot``, ``seed``, ``classes`` and ``kind``
    (its ``DatasetConfig`` fields), as labelling builds it, the sensors seeded by the scene seed: for ``single``, the
    object class drawn from ``[seed, scene_seed]``; for ``clutter_kitchen``, the kitchen of ``scene_seed`` with its
    other objects drawn from ``classes`` (its target a plate or a bowl, found by the segmenter). Returns
    ``(episode, target class, rng)``, the rng as the class draw left it."""
    from sim.episode import Episode

    rng = np.random.default_rng([int(seed), int(scene_seed)])
    cls = classes[int(rng.integers(len(classes)))]
    if kind == "single":
        ep = Episode.start(robot, "single", seed=scene_seed, object_class=cls, observe_seed=scene_seed)
        return ep, cls, rng
    pool = tuple(c for c in classes if c in TRAINING_CLASSES)
    options = {"pool": pool}
    if CLUTTER_TARGETS[kind] is not None:  # the kitchen's own targets, plates and bowls, are training classes
        options["targets"] = CLUTTER_TARGETS[kind]
    ep = Episode.start(robot, kind, seed=scene_seed, observe_seed=scene_seed, **options)
    return ep, ep.target.object_class, rng


def label_scene(cfg: DatasetConfig, scene_seed: int, out_dir) -> dict:
    """Label one scene (see the module docstring), write its shard, return its log row."""
    from grasp_opt import SHARD_VERSION, PlannerConfig, reduced_rgb, write_shard
    from sim.trial import JUDGE_VERSION

    ep, cls, rng = scene_episode(cfg.robot, cfg.seed, cfg.classes, scene_seed, cfg.kind)
    robot = ep.scene.robot
    if cfg.source == "planner":  # the planner's own configuration, with the round's model
        planner_cfg = PlannerConfig(n_candidates=cfg.n_candidates)
        scored = ep.score(
            seed=scene_seed, budget=cfg.sample_attempts, method=cfg.method, config=planner_cfg, model=cfg.model
        )
        plans, sources = _planner_choices(ep, scored, scene_seed, cfg.top_k)
    else:
        planner_cfg = PlannerConfig(n_candidates=cfg.n_candidates, image_candidates=False)
        scored = ep.score(seed=scene_seed, budget=cfg.sample_attempts, method="paper", config=planner_cfg)
        plans = []
        for s in rng.permutation(len(scored)):
            if len(plans) == cfg.per_scene:
                break
            plan = ep.plan_path(scored, scored.theta[s], seed=int(s))
            if plan is not None:
                plans.append(plan)
        sources = ["random"] * len(plans)
    outcomes = [ep.execute(p, mode=cfg.mode) for p in plans]
    # sample around the good grasps too: perturbed copies of each success, and of the copies that succeed
    # (up to ``explore_successes`` explored grasps), so that the labels hold good grasps and their near misses
    queue = [j for j, o in enumerate(outcomes) if o.success]
    explored = 0
    while queue and explored < cfg.explore_successes:
        j = queue.pop(0)
        explored += 1
        for k in range(cfg.explore_per_success):
            th = plans[j].theta.copy()
            th[: robot.n_arm] += rng.normal(scale=cfg.explore_arm_rad, size=robot.n_arm)
            th[robot.n_arm :] += rng.normal(scale=cfg.explore_hand, size=robot.dof - robot.n_arm)
            plan = ep.plan_path(scored, robot.limits.clip(th), seed=1000 + 100 * explored + k)
            if plan is not None:
                plans.append(plan)
                sources.append("explore")
                outcomes.append(ep.execute(plan, mode=cfg.mode))
                if outcomes[-1].success:
                    queue.append(len(plans) - 1)
    n = len(plans)
    theta = np.array([p.theta for p in plans]).reshape(n, robot.dof)
    T = np.array([p.transform_hand_to_world for p in plans]).reshape(n, 4, 4)
    F = scored.features_of(theta)
    IF = scored.image_features_at(T[:, :3, 3])
    arm = np.full(n, np.nan)
    if n and scene_seed % cfg.arm_check_every == 0:
        arm[0] = float(ep.execute(plans[0], mode="arm").success)
    obs = ep.observation
    shard = {
        "features": F,
        "image_features": IF,
        "theta": theta,
        "transform_hand_to_world": T,
        "success": np.array([o.success for o in outcomes], bool),
        "robust": np.array([o.robust_success for o in outcomes], bool),
        "strict": np.array([o.strict_success for o in outcomes], bool),
        "lift": np.array([o.lift_height for o in outcomes], float),
        "reason": np.array([o.failure_reason or "" for o in outcomes], dtype="U24"),
        "arm_success": arm,
        "source": np.array(sources, dtype="U16"),
        "object_class": np.array([cls] * n, dtype="U24"),
        "size_class": np.array([ep.target.size_class] * n, dtype="U8"),
        "scene_seed": np.full(n, scene_seed),
        "shard_version": np.array(SHARD_VERSION),
        "judge_version": np.array(JUDGE_VERSION),
        "feasible": np.array(len(scored)),
        # what train needs to recompute the features when their definition changes
        "depth": obs.depth.astype(np.float32),
        "K": obs.K,
        "transform_camera_to_world": obs.transform_camera_to_world,
        "transform_base_to_world": robot.transform_base_to_world,
    }
    if obs.rgb is not None and obs.rgb_K is not None:  # for image features beyond the stored ones
        shard["rgb"], shard["rgb_K"] = reduced_rgb(obs.rgb, obs.rgb_K)
        shard["transform_rgb_camera_to_world"] = obs.transform_rgb_camera_to_world
    write_shard(out_dir, scene_seed, shard)
    return {
        "seed": scene_seed,
        "class": cls,
        "n": n,
        "successes": int(shard["success"].sum()),
        "robust": int(shard["robust"].sum()),
        "feasible": len(scored),
        "sources": {k: sources.count(k) for k in sorted(set(sources))},
    }


def _planner_choices(ep, scored, scene_seed: int, top_k: int) -> tuple[list, list[str]]:
    """Where the planner goes (source ``"planner"``): the plans of the ``top_k`` best-scored rows that have a
    path (of the best ``top_k * PLAN_ATTEMPTS_PER_PICK``), each with the path seed ``plan()`` gives its rank,
    then those of the accepted refinements of the ``top_k`` best rows; with their sources."""
    from grasp_opt import RefineConfig, refine_grasps

    plans, sources = [], []
    order = scored.order()
    for rank, s in enumerate(order[: top_k * PLAN_ATTEMPTS_PER_PICK]):
        if sources.count("score_top") == top_k:
            break
        plan = ep.plan_path(scored, scored.theta[s], seed=scene_seed + rank)
        if plan is not None:
            plans.append(plan)
            sources.append("score_top")
    if len(scored) == 0:
        return plans, sources
    refined = refine_grasps(scored, RefineConfig(n_seeds=top_k))
    for report in refined.diagnostics["refinement"]:
        if report["decision"] != "accepted":  # the row kept its seed: labelled above already, or not a top one
            continue
        plan = ep.plan_path(refined, refined.theta[report["row"]], seed=scene_seed + report["rank"])
        if plan is not None:
            plans.append(plan)
            sources.append("refined")
    return plans, sources


def _label_scene_job(args) -> dict:
    cfg_dict, scene_seed, out_dir = args
    import sim  # noqa: F401  (sets MUJOCO_GL in a spawned worker)

    cfg = DatasetConfig(**{**cfg_dict, "classes": tuple(cfg_dict["classes"])})
    return label_scene(cfg, scene_seed, out_dir)


def generate_dataset(
    cfg: DatasetConfig, out_dir, progress=None, engine: str = "local", address: str | None = None
) -> dict:
    """Label ``cfg.scenes`` scenes into ``out_dir`` (resumable); returns a summary. Progress goes to
    ``progress`` (default: standard error). ``engine`` runs the scenes (:mod:`sim.dataset_engines`: ``local``
    processes, or ``ray`` on a local Ray instance or the cluster at ``address``); the shards, the log and the
    labels are the same whatever the engine. A folder is labelled by one run at a time (``labelling.lock`` in it,
    :data:`LOCK_NAME`): a second run into it is refused while the first lives."""
    cfg = cfg.validate()
    if cfg.model:  # every worker (a Ray node too) reads it by this path
        cfg = replace(cfg, model=str(Path(cfg.model).resolve()))
    progress = progress or sys.stderr
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    busy = f"{out} is being labelled (two runs into one folder would label the same scenes twice)"
    with hold_run_lock(out / LOCK_NAME, busy):
        return _label_folder(cfg, out, progress, engine, address)


#: The file that marks a folder as being labelled (the labelling process's host and pid, :mod:`sim.run_lock`).
LOCK_NAME = "labelling.lock"


def _label_folder(cfg: DatasetConfig, out: Path, progress, engine: str, address: str | None) -> dict:
    from grasp_opt import shard_path
    from sim.trial_log import TrialLog

    meta_path = out / "dataset.json"
    meta = {"config": asdict(cfg), "split": "validation" if cfg.validation else "training"}
    if cfg.model:
        meta["model_sha256"] = hashlib.sha256(Path(cfg.model).read_bytes()).hexdigest()
    if meta_path.is_file():
        old = json.loads(meta_path.read_text())
        if old["config"]["robot"] != cfg.robot or old["split"] != meta["split"]:
            raise SimError(f"{out} holds a {old['split']} dataset for {old['config']['robot']}: use another folder")
        if (old["config"].get("kind", "single"), old["config"].get("method", "paper")) != (cfg.kind, cfg.method):
            raise SimError(
                f"{out} holds {old['config'].get('kind', 'single')} scenes of the "
                f"{old['config'].get('method', 'paper')} method's rows: use another folder for {cfg.kind} and "
                f"{cfg.method}"
            )
        was = (old["config"].get("source", "random"), old.get("model_sha256"))
        if was != (cfg.source, meta.get("model_sha256")):
            what = "random grasps" if was[0] == "random" else f"the choices of the model with sha256 {was[1]}"
            raise SimError(
                f"{out} holds labels of {what}: each round's labels (a source and a model) go into their own "
                "folder; grasp-opt train --data reads several"
            )
    meta_path.write_text(json.dumps(meta, indent=1))
    _remove_partial_shards(out)  # a run killed while writing one (a shard is renamed into place whole)
    log = TrialLog(out / "trials.jsonl", ("seed",))
    seeds = cfg.scene_seeds()
    todo = [s for s in seeds if not (log.done(seed=s) and shard_path(out, s).is_file())]
    done = len(seeds) - len(todo)
    t0 = time.time()
    args = [(asdict(cfg), s, str(out)) for s in todo]
    workers = max(1, min(cfg.workers, os.cpu_count() or 1, len(todo) or 1)) if engine == "local" else cfg.workers
    try:
        with make_engine(engine, workers, address) as runner:
            print(
                f"[dataset] {len(todo)} of {len(seeds)} scenes to label on the {runner.describe()}",
                file=progress,
                flush=True,
            )
            for k, r in enumerate(runner.map_unordered(_label_scene_job, args), start=1):
                if not shard_path(out, r["seed"]).is_file():
                    raise SimError(
                        f"scene {r['seed']} finished but its shard is not in {out}: the workers wrote it elsewhere. "
                        "On a cluster the output folder must be shared (the same path on every node)"
                    )
                log.append(r)
                done += 1
                rows = [row for row in log.rows if row["seed"] in set(seeds)]
                rate = (time.time() - t0) / k
                eta = rate * (len(seeds) - done)
                print(
                    f"[dataset] {done}/{len(seeds)} scenes, {sum(x['n'] for x in rows)} trials "
                    f"({sum(x['successes'] for x in rows)} successes, {sum(x.get('robust', 0) for x in rows)} "
                    f"robust), {rate:.1f} s/scene, eta {eta:.0f} s",
                    file=progress,
                    flush=True,
                )
    except KeyboardInterrupt:  # the engine has stopped its workers (abort) on the way out of the with block
        _remove_partial_shards(out)
        print(
            f"[dataset] interrupted: {done} of {len(seeds)} scenes are labelled in {out} (the scenes in flight "
            "were discarded); run the same command again to resume",
            file=progress,
            flush=True,
        )
        raise
    rows = {r["seed"]: r for r in log.rows}
    return {
        "scenes": len(seeds),
        "trials": int(sum(rows[s]["n"] for s in seeds)),
        "successes": int(sum(rows[s]["successes"] for s in seeds)),
        "robust": int(sum(rows[s].get("robust", 0) for s in seeds)),  # 0 for scenes logged before robust labels
    }


def _remove_partial_shards(out: Path) -> None:
    for tmp in out.glob("shard_*.tmp.npz"):
        tmp.unlink(missing_ok=True)
