"""The paper's Table 1: grasping single novel objects (13 classes) with wam_barrett, random poses.

    python -m benchmarks.table1 --robot wam_barrett --trials-per-class 10 --method paper \\
        --out results/table1_paper.json --seed 7
    python -m benchmarks.table1 --split validation --method geometric --trials-per-class 4
    python -m benchmarks run table1_validation    # the spec: both robots, both methods, the comparison

``--split test`` (the default) runs the 13 novel classes: a test run needs a clean commit and a seed offset
(``--seed``) that no earlier Table 1 test result in the output folder used, whose scenes (the offset plus 0 .. N-1
per class) none of that configuration's earlier test runs ran (:func:`benchmarks.splits.check_test_run`).
``--split validation`` runs the validation split instead: held-out scenes of the training classes and the
scanned meshes of ``shared/validation/ycb`` (:mod:`benchmarks.splits`), ``--trials-per-class`` poses each.
The target is found by the planner's segmenter (``--target segmented``, the default) or given as the
ground-truth mask (``--target oracle``); ``--grip-force`` sets the hand's stall force (N) in the judge.

Per trial: a ``single`` scene of the class (seed = trial index + class offset), the simulated sensors, the
planner (shipped model unless ``--model``), and, when it returns a grasp and a plan, the arm-mode harness
following the planned path. "Prediction" = the planner returned a grasp and a plan; "success" = the object
was lifted and held (docs/harness.md); "strict" adds the slip thresholds. Aggregated per class, per size
(small / medium / large) and overall, each with the executed grasps' families (``families``,
:mod:`sim.grasp_family`); ``--mesh PATH`` runs the trials on a user mesh instead of the classes.
Each trial is one :class:`sim.episode.Episode`; rows are appended to ``<out>.trials.jsonl`` as they finish
(:class:`sim.trial_log.TrialLog`): a rerun continues where it stopped. Writes the JSON and a bar chart
``<out>.png``. ``--seed`` shifts every scene seed (another sample of poses); ``--mass`` sets a mesh's mass.
``--oracle K`` also executes (arm mode) the next K ranked plannable configurations of each scene after the
planner's choice (``Episode.score`` / ``plan_path`` / ``execute``, the same scored set as the plan) and
reports in how many scenes at least one of the K + 1 lifts (the per-scene oracle of the candidates): the
top-1's success over that rate says whether the score or the candidates limit the success rate.

The command line makes its arguments into a :class:`benchmarks.runner.Spec` and runs it (:class:`Table1` is the
benchmark the runner calls); the shipped specs are ``benchmarks/specs/table1_*.py``.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from benchmarks._common import add_judge_arguments, check_judge_arguments, hold_option, save_figure


def trial_row(
    robot,
    cls: str | None,
    mesh,
    seed: int,
    method: str,
    model,
    budget,
    oracle: int = 0,
    target: str = "segmented",
    trial_config=None,
    depth_config=None,
) -> dict:
    """One trial: the episode on a ``single`` scene, arm mode, its record; with ``oracle`` K also the
    outcomes of the next K ranked plannable configurations (``oracle_successes``) and the score of each of the
    K + 1 (``oracle_scores``: the planner's choice first; the learned log-score for every method that has one).
    ``depth_config``: the scene's depth camera (:class:`sim.sensors.DepthCameraConfig`; None: its default)."""
    from sim.episode import run_episode

    t0 = time.perf_counter()
    ep = run_episode(
        robot,
        "single",
        seed,
        method=method,
        mode="arm",
        model=model,
        budget=budget,
        object_class=cls,
        mesh_object=mesh,
        target=target,
        trial_config=trial_config,
        **({} if depth_config is None else {"depth_config": depth_config}),
    )
    row = ep.record()
    if oracle > 0:
        row["oracle_k"] = oracle
        row["oracle_successes"] = []
        row["oracle_scores"] = []
        if row["prediction"]:
            scored = ep.score(seed=seed, budget=budget, method=method)  # the same scored set as the plan
            planned = 0
            for rank, i in enumerate(scored.order()):
                if planned > oracle:
                    break
                plan = ep.plan_path(scored, scored.theta[i], seed=seed + rank)
                if plan is None:
                    continue
                if planned > 0:  # the first plannable one is the planner's choice, executed above
                    row["oracle_successes"].append(bool(ep.execute(plan, mode="arm", config=trial_config).success))
                row["oracle_scores"].append(float(scored.score[i]))
                planned += 1
        row["oracle_any"] = bool(row["success"] or any(row["oracle_successes"]))
    row["trial_s"] = time.perf_counter() - t0
    return row


def _rerank(rows: list[dict]) -> float:
    """Success rate if each scene executed, of the top K + 1 it executed, the one with the best score (the
    method's own order re-ranked by the score; NaN without scores)."""
    picks = []
    for r in rows:
        scores, outcomes = r.get("oracle_scores") or [], [bool(r["success"]), *r["oracle_successes"]]
        if len(scores) != len(outcomes):
            if not r.get("prediction", True):  # no grasp: a failure whatever the order
                picks.append(False)
            continue  # a row logged without scores
        picks.append(outcomes[int(np.argmax(scores))])
    return float(np.mean(picks)) if picks else float("nan")


def oracle_summary(rows: list[dict]) -> dict | None:
    """Top-1 successes against the scenes where at least one of the top K + 1 plannable lifts."""
    rows = [r for r in rows if "oracle_any" in r]
    if not rows:
        return None
    top1, anyk = sum(r["success"] for r in rows), sum(r["oracle_any"] for r in rows)
    extra = [s for r in rows for s in r["oracle_successes"]]
    return {
        "k": rows[0]["oracle_k"],
        "scenes": len(rows),
        "top1_successes": int(top1),
        "oracle_successes": int(anyk),
        "oracle_rate": anyk / len(rows),
        "top1_over_oracle": top1 / anyk if anyk else float("nan"),
        "score_rerank_success_rate": _rerank(rows),
        "next_k_success_rate": float(np.mean(extra)) if extra else float("nan"),
    }


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = payload["per_class"]
    names = list(per)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(12, 4.5))
    ax.bar(x - 0.2, [per[n]["prediction_rate"] * 100 for n in names], 0.4, label="prediction")
    ax.bar(x + 0.2, [per[n]["success_rate"] * 100 for n in names], 0.4, label="grasp success")
    ax.set_xticks(x, [n.replace("_", "\n") for n in names], fontsize=8)
    ax.set_ylabel("%")
    ax.set_ylim(0, 100)
    o = payload["overall"]
    ax.set_title(
        f"Table 1 ({payload['config']['robot']}, method {payload['config']['method']}): overall prediction "
        f"{o['prediction_rate'] * 100:.1f}%, success {o['success_rate'] * 100:.1f}% "
        f"({o['trials']} trials; paper: 81.3% / 76%)",
        fontsize=10,
    )
    ax.legend()
    return save_figure(fig, out)


@dataclass(frozen=True)
class MeshFile:
    """A mesh of the validation split, loaded (once per process) only when a trial on it runs."""

    path: Path
    mass_kg: float

    @property
    def object_class(self) -> str:
        return f"mesh:{self.path.stem}"  # the class sim.mesh_objects gives a loaded mesh

    def load(self):
        key = (str(self.path), self.mass_kg)
        if key not in _LOADED:
            from sim.mesh_objects import load_mesh_object

            _LOADED[key] = load_mesh_object(self.path, mass=self.mass_kg)
        return _LOADED[key]


_LOADED: dict = {}


def trial_plan(
    split: str, n: int, seed_offset: int, mesh=None, meshes: bool = True, classes=None
) -> tuple[list[tuple], list[str]]:
    """The trials ``(class or None, mesh or None, scene seed)`` of a run and the object names in order: ``n`` per
    novel class (``test``), per training class (held-out scenes) and, with ``meshes``, per validation mesh (a
    :class:`MeshFile`; ``validation``), or on ``mesh`` (a loaded :mod:`sim.mesh_objects` spec; split ``user``).
    ``classes`` (validation only): just these training classes (held-out scenes) and validation-only shapes
    (``sim.objects.VALIDATION_CLASSES``, :func:`benchmarks.splits.validation_shape_seeds`), no meshes."""
    from benchmarks.runner import SpecError
    from benchmarks.splits import VALIDATION_MESHES, validation_dir, validation_scene_seeds, validation_shape_seeds
    from sim.objects import NOVEL_CLASSES, TRAINING_CLASSES, VALIDATION_CLASSES

    if mesh is not None:
        return [(None, mesh, 5000 + seed_offset + t) for t in range(n)], [mesh.object_class]
    if split == "test":
        if classes is not None:
            raise SpecError("option classes is for the validation split; a test run takes the 13 novel classes")
        trials = [(c, None, 10_000 * (i + 1) + seed_offset + t) for i, c in enumerate(NOVEL_CLASSES) for t in range(n)]
        return trials, list(NOVEL_CLASSES)
    if classes is not None:
        allowed = TRAINING_CLASSES + VALIDATION_CLASSES
        wrong = [c for c in classes if c not in allowed]
        if wrong or not classes:
            raise SpecError(
                f"option classes: {wrong or 'none given'} not validation classes; use any of {', '.join(allowed)}"
            )
        trials = []
        for c in classes:
            seeds = (
                validation_scene_seeds(c, n, seed_offset)
                if c in TRAINING_CLASSES
                else validation_shape_seeds(c, n, seed_offset)
            )
            trials += [(c, None, s) for s in seeds]
        return trials, list(classes)
    trials = [(c, None, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, n, seed_offset)]
    names = list(TRAINING_CLASSES)
    if not meshes:
        return trials, names
    folder = validation_dir()
    if not folder.is_dir():
        raise SpecError(f"split validation: no validation meshes at {folder}; set GRASP_OPT_VALIDATION to their folder")
    for i, vm in enumerate(VALIDATION_MESHES):
        mesh_file = MeshFile(folder / vm.file, vm.mass_kg)
        base = validation_scene_seeds(TRAINING_CLASSES[0], 1, 100 + 10 * i + seed_offset)[0]
        trials += [(None, mesh_file, base + t) for t in range(n)]
        names.append(mesh_file.object_class)
    return trials, names


#: ``targets`` options of :class:`Table1`: every trial, or only those whose target the depth camera returns no depth on.
TARGET_SETS = ("all", "dark")

#: A target with fewer of its pixels (ground truth) carrying a depth return than this is dark (the rule reads a
#: target of fewer than 10 points as having no depth, ``grasp_opt.methods.geometric``).
DARK_MAX_PIXELS = 10


def dark_target(robot, cls: str | None, mesh, seed: int, depth_config=None) -> bool:
    """Whether the depth camera returns (almost) no depth on a trial's target: fewer than :data:`DARK_MAX_PIXELS` of
    the target's pixels (the ground-truth mask, as the trial's episode observes it) carry a range. The harness's
    selection, from the scene and its observation alone (no plan, no physics beyond the settling)."""
    from sim.scene import make_scene

    if isinstance(mesh, MeshFile):
        mesh = mesh.load()
    scene = make_scene(
        "single",
        robot,
        seed=seed,
        object_class=cls,
        mesh_object=mesh,
        **({} if depth_config is None else {"depth_config": depth_config}),
    )
    obs, truth = scene.observe()
    return int(np.count_nonzero(truth.target_mask() & (obs.depth > 0))) < DARK_MAX_PIXELS


class Table1:
    """Table 1 as a runner benchmark (:mod:`benchmarks.runner`): one run per robot and method; a unit is one
    trial (class or mesh, scene seed), keyed in the log by seed, method and class. Options: ``model`` (a model
    JSON, ``"heuristic"``, or None: the shipped one), ``budget`` (sampling attempts per plan; None: the planner's),
    ``oracle`` (K: also execute the next K ranked plannable grasps), ``meshes`` (validation: False leaves the
    scanned meshes out, the held-out training-class scenes only), ``classes`` (validation: only these training
    classes and validation-only shapes, e.g. ``("upturned_bowl",)``), ``mesh`` (a user mesh instead of the
    classes; split ``user``), ``mesh_scale``, ``mass`` (kg) and ``allow_open`` for it, ``depth_noise_m`` (the
    depth camera's range noise, the standard deviation on the z-depth in m; None: the sensor's default,
    :class:`sim.sensors.DepthCameraConfig`): an ablation of the sensor, the same scenes otherwise; ``hold`` (how the
    fingers hold after closing, ``"position"`` or ``"torque"``, :attr:`sim.trial.TrialConfig.hold`; None: the hand
    metadata's): an ablation of the judge's finger drive; ``targets`` (:data:`TARGET_SETS`: ``"all"``, or ``"dark"``:
    only the trials whose target the depth camera returns no depth on, :func:`dark_target`, so that the few of them
    in a split are measured by scanning many scenes)."""

    name = "table1"
    key_fields = ("seed", "method", "class")
    pair_fields = ("class", "seed")
    together = False
    guarded = True
    options = {"model": None, "budget": None, "oracle": 0, "meshes": True, "mesh": None, "mesh_scale": 1.0,
               "mass": None, "allow_open": False, "classes": None, "depth_noise_m": None, "hold": None,
               "targets": "all"}  # fmt: skip

    def prepare(self, spec, robot_name: str, methods, out: Path):
        import sim  # noqa: F401
        from benchmarks.runner import Prepared, SpecError
        from grasp_opt import GraspModel, get_method, heuristic_model
        from kinematics import load_robot
        from sim.errors import ObjectError
        from sim.harness import TrialConfig
        from sim.mesh_objects import load_mesh_object
        from sim.sensors import DepthCameraConfig

        o = {**self.options, **spec.options}
        (method,) = methods
        if o["oracle"] < 0:
            raise SpecError("option oracle must be >= 0")
        noise = o["depth_noise_m"]
        if noise is not None and not (
            isinstance(noise, (int, float)) and not isinstance(noise, bool) and np.isfinite(noise) and noise >= 0
        ):
            raise SpecError(f"option depth_noise_m must be a standard deviation >= 0 in metres or None; got {noise!r}")
        hold = hold_option(o["hold"])
        if o["targets"] not in TARGET_SETS:
            raise SpecError(f"option targets must be one of {', '.join(TARGET_SETS)}; got {o['targets']!r}")
        if (spec.split == "user") != (o["mesh"] is not None):
            raise SpecError("split 'user' runs a mesh (option mesh) and a mesh runs split 'user'")
        try:
            get_method(method)
        except (KeyError, ValueError) as e:
            raise SpecError(str(e)) from None
        robot = load_robot(robot_name)
        if o["model"] == "heuristic":
            model = heuristic_model(robot)
        else:
            model = GraspModel.load(o["model"]) if o["model"] else None
        mesh = None
        if o["mesh"] is not None:
            try:
                mesh = load_mesh_object(o["mesh"], scale=o["mesh_scale"], mass=o["mass"], allow_open=o["allow_open"])
            except ObjectError as e:
                raise SpecError(
                    f"--mesh {o['mesh']}: {e} (flags: --mesh-scale to rescale, --allow-open with --mass "
                    "for an open mesh)"
                ) from None
        classes = None if o["classes"] is None else tuple(o["classes"])
        trials, names = trial_plan(spec.split, spec.trials_per_unit, spec.seed_offset, mesh, o["meshes"], classes)
        depth = None if noise is None else DepthCameraConfig(noise_sigma=float(noise)).validate()
        if o["targets"] == "dark":
            trials = [(c, m, s) for c, m, s in trials if dark_target(robot, c, m, s, depth)]
        grip = spec.judge.grip_force
        run_id = f"{robot.name}/{method}/{spec.judge.target}/model={o['model']}/budget={o['budget']}/grip={grip}"
        if noise is not None:  # a log of the default sensor is not continued with another
            run_id += f"/depth_noise={float(noise):g}"
        if hold is not None:  # nor a log of the hand's hold with another
            run_id += f"/hold={hold}"
        if o["targets"] != "all":
            run_id += f"/targets={o['targets']}"
        config = {"robot": robot_name, "split": spec.split, "trials_per_class": spec.trials_per_unit, "method": method,
                  "model": o["model"], "budget": o["budget"], "target": spec.judge.target, "grip_force": grip,
                  "mesh": o["mesh"], "mesh_scale": o["mesh_scale"], "mass": o["mass"], "allow_open": o["allow_open"],
                  "seed": spec.seed_offset, "out": str(out), "oracle": o["oracle"], "classes": names,
                  "meshes": o["meshes"], "depth_noise_m": noise, "hold": hold,
                  "targets": o["targets"]}  # fmt: skip
        state = {"trials": trials, "names": names, "model": model, "budget": o["budget"], "oracle": o["oracle"],
                 "trial_config": TrialConfig(grip_force=grip, hold=hold), "depth_config": depth}  # fmt: skip
        return Prepared(
            robot,
            tuple(methods),
            run_id,
            [s for _, _, s in trials],
            len(trials),
            o["model"],
            spec.judge.target,
            {"grip_force": grip},
            config,
            state,
        )

    def units(self, run, log):
        return run.state["trials"]

    def run_unit(self, run, unit, log) -> None:
        cls, mesh, seed = unit
        (method,) = run.methods
        name = cls if mesh is None else mesh.object_class
        if log.done(seed=seed, method=method, **{"class": name}):
            return
        st = run.state
        if isinstance(mesh, MeshFile):
            mesh = mesh.load()
        log.append(
            trial_row(
                run.robot,
                cls,
                mesh,
                seed,
                method,
                st["model"],
                st["budget"],
                st["oracle"],
                run.target,
                st["trial_config"],
                st["depth_config"],
            )
        )

    def describe(self, run, row: dict, log) -> str:
        rows = log.select(method=run.methods[0])
        ok = sum(r["success"] for r in rows)
        return (
            f"{row['class']}: prediction {row['prediction']}, success {row['success']} ({row['failure_reason']}); "
            f"{ok}/{len(rows)} successes"
        )

    def payload(self, run, log, prov: dict) -> dict:
        from sim.trial_log import aggregate, aggregate_by

        (method,) = run.methods
        names = run.state["names"]
        keys = {(s, cls if mesh is None else mesh.object_class) for cls, mesh, s in run.state["trials"]}
        rows = [r for r in log.select(method=method) if (r["seed"], r["class"]) in keys]
        return {
            "benchmark": "table1",
            "config": run.config,
            "provenance": prov,
            "per_class": aggregate_by(rows, "class", names),
            "per_size": aggregate_by(rows, "size", ("small", "medium", "large")),
            "overall": aggregate(rows),
            "plan_s_median": float(np.median([r["plan_s"] for r in rows])) if rows else float("nan"),
            "failure_reasons": {
                f: sum(str(r["failure_reason"]) == f for r in rows)
                for f in sorted({str(r["failure_reason"]) for r in rows})
            },
            "oracle": oracle_summary(rows),
            "seeds": [r["seed"] for r in rows],
            "paper": {"prediction_rate": 0.813, "success_rate": 0.76},
            "trials": rows,
        }

    def finish(self, payload: dict, out: Path) -> dict:
        if payload["trials"]:
            chart(payload, out.with_suffix(".png"))
        return {k: payload[k] for k in ("overall", "per_size", "plan_s_median", "oracle")}


BENCHMARK = Table1()


def main(argv: list[str] | None = None) -> int:
    """The Table 1 command line: its arguments made into a :class:`benchmarks.runner.Spec` and run."""
    from benchmarks.runner import Judge, Spec, SpecError, run_spec
    from benchmarks.splits import SplitProtocolError

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett", help="built-in robot name or robot folder (default %(default)s)")
    p.add_argument(
        "--split",
        choices=("test", "validation"),
        default="test",
        help="the novel classes (test) or the validation split (default %(default)s)",
    )
    p.add_argument("--trials-per-class", type=int, default=10, help="trials per class (default %(default)s)")
    p.add_argument("--method", default="paper", help="grasp method name (default %(default)s)")
    p.add_argument(
        "--model",
        default=None,
        help="model JSON, or 'heuristic' for the heuristic score (default: "
        "the shipped one; a robot without one uses the heuristic score, with a warning)",
    )
    p.add_argument("--budget", type=int, default=None, help="sampling attempts per plan (default: planner's)")
    add_judge_arguments(p, grip_force=True)
    p.add_argument("--mesh", default=None, help="run on this user mesh (OBJ/STL/PLY, metres) instead of the classes")
    p.add_argument("--mesh-scale", type=float, default=1.0, help="scale applied to --mesh (default %(default)s)")
    p.add_argument("--mass", type=float, default=None, help="mass of --mesh in kg (default: from a density)")
    p.add_argument("--allow-open", action="store_true", help="use an open --mesh as it is (needs --mass)")
    p.add_argument("--seed", type=int, default=0, help="offset of every trial's scene seed (default %(default)s)")
    p.add_argument(
        "--depth-noise-m",
        type=float,
        default=None,
        help="the depth camera's range noise, standard deviation on the z-depth in m (default: the sensor's, 0.02)",
    )
    p.add_argument("--out", default=None, help="output JSON (default results/table1_<method>.json)")
    p.add_argument(
        "--oracle",
        type=int,
        default=0,
        help="also execute the next K ranked plannable grasps of each "
        "scene and report the per-scene oracle (default %(default)s: off)",
    )
    args = p.parse_args(argv)
    if args.seed < 0 or args.trials_per_class < 1 or args.oracle < 0:
        p.error("--seed and --oracle must be >= 0 and --trials-per-class >= 1")
    check_judge_arguments(p, args)
    options = {"model": args.model, "budget": args.budget, "oracle": args.oracle, "mesh": args.mesh,
               "mesh_scale": args.mesh_scale, "mass": args.mass, "allow_open": args.allow_open,
               "depth_noise_m": args.depth_noise_m}  # fmt: skip
    try:
        spec = Spec(
            "table1",
            "table1",
            "user" if args.mesh else args.split,
            (args.robot,),
            (args.method,),
            args.trials_per_class,
            args.seed,
            Judge(args.target, args.grip_force),
            args.out or f"results/table1_{args.method}.json",
            options=options,
        )
        run_spec(spec)
    except (SpecError, SplitProtocolError) as e:
        p.error(str(e))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
