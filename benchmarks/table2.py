"""The paper's Table 2: grasping in clutter, the target given only as an image mask.

    python -m benchmarks.table2 --trials-per-class 20 --out results/table2.json
    python -m benchmarks run table2_test --seed-offset N    # the spec (benchmarks/specs/table2_test.py)

Scenes: ``clutter_terrain`` (target a cardboard tube or a rock, on uneven ground) and ``clutter_kitchen`` (target a
plate or a bowl), more than five objects each, touching allowed. The planner sees the observation only; the target is
found by the planner's segmenter, named by a click on it (``--target segmented``, the default: :mod:`sim.episode`), or
given as the ground-truth mask (``--target oracle``, as the paper gave the target as an image region). ``--seed``
offsets every scene seed; a test run needs a clean commit, a seed offset no earlier Table 2 result used, and none of
the ``--max-scenes`` seeds per kind it may draw among those an earlier test run of its configuration ran
(:func:`benchmarks.splits.check_test_run`, :func:`benchmarks.splits.check_fresh_seeds`). The whole arm executes the
planned path (arm mode) from home, the approach
planned by the configured approach planner (``rrt_connect``: the straight joint segment where valid).

Each scene is planned and executed once per method (``--methods``, default the paper's and the image-only
baseline), on the same observation. Scene seeds run per kind, in order, until every target class of the kind
has ``--trials-per-class`` trials of the first method (at most ``--max-scenes`` scenes per kind; the target's
class is drawn with the scene, so one class may get more). Rows (one per scene and method:
:meth:`sim.episode.Episode.record` plus the approach diagnostics) are appended to ``<out>.trials.jsonl``
(:class:`sim.trial_log.TrialLog`): a rerun continues where it stopped. Per kind, per class and per method:
prediction (a grasp and a plan were returned), grasp success and strict success (docs/harness.md). The
paper: 75% for its method in these scenes, under 5% for image-only. Writes the JSON and ``<out>.png``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from benchmarks._common import add_judge_arguments, save_figure

KINDS = {"clutter_terrain": ("cardboard_tube", "rock"), "clutter_kitchen": ("plate", "bowl")}
SEED_BASE = {"clutter_terrain": 50_000, "clutter_kitchen": 60_000}
#: The validation split's kitchen scenes: seeds from here (``benchmarks.splits.VALIDATION_SEED_BASE`` + 60_000, which
#: no other experiment uses), the other objects drawn from the training classes only (``clutter_kitchen``'s ``pool``).
VALIDATION_KITCHEN_SEED_BASE = 2_060_000
VALIDATION_POOL = ("plate", "bowl", "block")
#: The validation split's terrain scenes: seeds from here (``benchmarks.splits.VALIDATION_SEED_BASE`` + 50_000), the
#: target a training class (:data:`VALIDATION_KINDS`), the other objects of :data:`VALIDATION_POOL`, on the same ground.
VALIDATION_TERRAIN_SEED_BASE = 2_050_000
#: The validation split's target classes per kind: training classes only (the test terrain's tubes and rocks are not).
VALIDATION_KINDS = {"clutter_terrain": ("block", "bowl"), "clutter_kitchen": ("plate", "bowl")}
VALIDATION_SEED_BASES = {
    "clutter_terrain": VALIDATION_TERRAIN_SEED_BASE,
    "clutter_kitchen": VALIDATION_KITCHEN_SEED_BASE,
}


def approach_fields(result) -> dict:
    """The chosen grasp's approach diagnostics as flat row fields (``approach_*``)."""
    a = None if result is None else result.approach
    if a is None:
        return {"approach_used": None}
    return {
        "approach_used": a.used,
        "approach_status": a.status,
        "approach_s": a.time_s,
        "approach_length_rad": a.path_length_rad,
        "approach_straight_blocked": a.straight_blocked,
        "approach_waypoints": a.n_waypoints,
    }


def scene_rows(
    robot, kind: str, seed: int, methods, log, model=None, target: str = "segmented", scene_options=None
) -> list[dict]:
    """One scene (``scene_options`` passed to the scene kind), observed once, planned and executed with each
    method not yet in ``log``."""
    from sim.episode import Episode

    todo = [m for m in methods if not log.done(seed=seed, method=m)]
    if not todo:
        return []
    t0 = time.perf_counter()
    first = Episode.start(robot, kind, seed=seed, target=target, **(scene_options or {}))
    t_scene = time.perf_counter() - t0
    rows = []
    planner = None
    for method in todo:
        t = time.perf_counter()
        ep = Episode(
            first.scene,
            first.observation,
            first.truth,
            timings=dict(first.timings),
            _planner=planner,
            target_source=first.target_source,
            segmentation=first.segmentation,
        )
        ep.plan(seed=seed, method=method, model=model)
        planner = ep.planner()
        if ep.result.ok:
            ep.execute(mode="arm")
        row = ep.record()
        row.update(kind=kind, n_objects=len(first.scene.objects), **approach_fields(ep.result))
        row["trial_s"] = time.perf_counter() - t + (t_scene if method == todo[0] else 0.0)
        log.append(row)
        rows.append(row)
    return rows


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    methods = payload["config"]["methods"]
    labels, groups = [], []
    for kind, per in payload["per_kind_class"].items():
        for cls in per:
            labels.append(f"{kind.replace('clutter_', '')}\n{cls.replace('_', ' ')}")
            groups.append(per[cls])
    x = np.arange(len(labels))
    w = 0.8 / (2 * len(methods))
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k, m in enumerate(methods):
        ax.bar(
            x + (2 * k) * w - 0.4 + w / 2,
            [g.get(m, {}).get("prediction_rate", np.nan) * 100 for g in groups],
            w,
            label=f"{m}: prediction",
            alpha=0.5,
        )
        ax.bar(
            x + (2 * k + 1) * w - 0.4 + w / 2,
            [g.get(m, {}).get("success_rate", np.nan) * 100 for g in groups],
            w,
            label=f"{m}: success",
        )
    ax.axhline(75, color="k", ls="--", lw=0.8, label="paper: 75% (its method)")
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("%")
    ax.set_ylim(0, 100)
    ax.set_title(f"Table 2 (clutter, {payload['config']['robot']}, target as an image mask)", fontsize=10)
    ax.legend(fontsize=7)
    return save_figure(fig, out)


def summarise(rows: list[dict], methods, kinds=None, targets: dict | None = None) -> dict:
    """Per kind and class, per kind and overall, per method; ``kinds`` (default every kind of :data:`KINDS`) are the
    kinds the run drew scenes of, ``targets`` each kind's target classes (default :data:`KINDS`)."""
    from sim.trial_log import aggregate

    targets = KINDS if targets is None else targets
    per_kind_class: dict = {}
    per_kind: dict = {}
    for kind in KINDS if kinds is None else kinds:
        classes = targets[kind]
        per_kind_class[kind] = {
            c: {
                m: aggregate(r for r in rows if r["kind"] == kind and r["class"] == c and r["method"] == m)
                for m in methods
            }
            for c in classes
        }
        per_kind[kind] = {m: aggregate(r for r in rows if r["kind"] == kind and r["method"] == m) for m in methods}
    overall = {m: aggregate(r for r in rows if r["method"] == m) for m in methods}
    blocked = [r for r in rows if r.get("approach_straight_blocked")]
    approach = {
        "planned": sum(r.get("approach_used") is not None for r in rows),
        "via_rrt_connect": sum(r.get("approach_used") == "rrt_connect" for r in rows),
        "success_rate_via_rrt_connect": float(np.mean([r["success"] for r in blocked])) if blocked else float("nan"),
    }
    return {"per_kind_class": per_kind_class, "per_kind": per_kind, "overall": overall, "approach": approach}


def small_validation_meshes() -> tuple:
    """The validation split's meshes (:data:`benchmarks.splits.VALIDATION_MESHES`) of the small size class (they fit
    inside a hand: the cans, the fruit, the cups, the cube), loaded as :class:`sim.objects.ObjectSpec`."""
    from benchmarks.splits import VALIDATION_MESHES, validation_dir
    from benchmarks.table1 import MeshFile

    loaded = [MeshFile(validation_dir() / m.file, m.mass_kg).load() for m in VALIDATION_MESHES]
    return tuple(spec for spec in loaded if spec.size_class == "small")


def failure_counts(rows: list[dict]) -> dict[str, int]:
    reasons = [str(r["failure_reason"]) for r in rows]
    return {f: reasons.count(f) for f in sorted(set(reasons))}


class Table2:
    """Table 2 as a runner benchmark (:mod:`benchmarks.runner`): one run per robot with all its methods on the
    same scenes; a unit is one scene (kind, seed), drawn per kind until every target class has
    ``trials_per_unit`` trials of the first method; rows keyed by seed and method. Split ``test`` (the default
    scenes), or ``validation``: the kinds' scenes with training-class targets only (:data:`VALIDATION_KINDS`: the
    kitchen's plates and bowls; on the terrain blocks and bowls in place of the test's tubes and rocks), at seeds
    from :data:`VALIDATION_SEED_BASES`, the other objects of :data:`VALIDATION_POOL`; the kitchen alone unless
    ``kinds`` is given. Options: ``model`` (a model JSON; None: the shipped one), ``kinds`` (the scene kinds),
    ``max_scenes`` (per kind), ``mesh_neighbours`` (validation only: the kitchen's other objects drawn from
    :data:`VALIDATION_POOL` and the small validation meshes, :func:`small_validation_meshes`, as the test kitchen's
    are from training classes, mugs and apples)."""

    name = "table2"
    key_fields = ("seed", "method")
    pair_fields = ("seed",)
    together = True
    guarded = True
    options = {"model": None, "kinds": tuple(KINDS), "max_scenes": 80, "mesh_neighbours": False}

    def prepare(self, spec, robot_name: str, methods, out: Path):
        from benchmarks.runner import Prepared, SpecError
        from benchmarks.splits import RESULTS_DIR, SplitProtocolError, check_fresh_seeds
        from grasp_opt import GraspModel, get_method
        from kinematics import load_robot

        o = {**self.options, **spec.options}
        if spec.split not in ("test", "validation"):
            raise SpecError(f"Table 2's scenes are of the test or validation split; got split {spec.split!r}")
        if spec.judge.grip_force is not None:
            raise SpecError("Table 2 takes no judge grip_force (the harness uses hand.json's)")
        if not methods:
            raise SpecError("Table 2 runs at least one method")
        for m in methods:
            try:
                get_method(m)
            except ValueError as e:
                raise SpecError(str(e)) from None
        validation = spec.split == "validation"
        targets = VALIDATION_KINDS if validation else KINDS
        kinds = list(o["kinds"]) if not validation or "kinds" in spec.options else ["clutter_kitchen"]
        unknown = set(kinds) - set(KINDS)
        if unknown:
            raise SpecError(f"unknown kinds {sorted(unknown)}; Table 2's kinds: {', '.join(KINDS)}")
        if o["max_scenes"] < 1:
            raise SpecError("option max_scenes must be >= 1")
        robot = load_robot(robot_name)
        model = GraspModel.load(o["model"]) if o["model"] else None
        run_id = f"{robot.name}/{','.join(methods)}/{spec.judge.target}/model={o['model']}"
        if validation:
            run_id += "/validation" + ("/mesh_neighbours" if o["mesh_neighbours"] else "")
        elif Path(out).resolve().parent == RESULTS_DIR:  # a reported test run: every seed it may draw is new
            candidates = [SEED_BASE[k] + spec.seed_offset + i for k in kinds for i in range(o["max_scenes"])]
            try:
                check_fresh_seeds(candidates, out, "table2", run_id)
            except SplitProtocolError as e:
                raise SpecError(str(e)) from None
        extras = ()
        if o["mesh_neighbours"]:
            if not validation:
                raise SpecError("option mesh_neighbours is for the validation split (its meshes are validation's)")
            extras = small_validation_meshes()
        config = {"robot": robot_name, "trials_per_class": spec.trials_per_unit, "max_scenes": o["max_scenes"],
                  "methods": list(methods), "kinds": kinds, "model": o["model"], "target": spec.judge.target,
                  "seed": spec.seed_offset, "out": str(out), "targets": {k: list(targets[k]) for k in kinds},
                  "split": spec.split}  # fmt: skip
        if validation:
            config["pool"] = list(VALIDATION_POOL)
        if extras:
            config["mesh_neighbours"] = [e.object_class for e in extras]
        state = {"model": model, "kinds": kinds, "max_scenes": o["max_scenes"], "trials": spec.trials_per_unit,
                 "offset": spec.seed_offset, "validation": validation, "targets": targets}  # fmt: skip
        state["extras"] = extras
        return Prepared(robot, tuple(methods), run_id, [], None, o["model"], spec.judge.target, {}, config, state)

    def units(self, run, log):
        st, first = run.state, run.methods[0]
        for kind in st["kinds"]:
            base = VALIDATION_SEED_BASES[kind] if st["validation"] else SEED_BASE[kind]
            for k in range(st["max_scenes"]):
                seed = base + st["offset"] + k
                used = set(run.seeds)
                mine = [r for r in log.rows if r["seed"] in used and r["method"] == first]
                if min(sum(r["class"] == c for r in mine) for c in st["targets"][kind]) >= st["trials"]:
                    break
                run.seeds.append(seed)
                yield kind, seed

    def run_unit(self, run, unit, log) -> None:
        kind, seed = unit
        options = None
        if run.state["validation"]:
            options = {"pool": VALIDATION_POOL}
            if kind == "clutter_terrain":
                options["targets"] = VALIDATION_KINDS[kind]
            elif run.state["extras"]:
                options["extras"] = run.state["extras"]
        scene_rows(run.robot, kind, seed, run.methods, log, run.state["model"], run.target, options)

    def describe(self, run, row: dict, log) -> str:
        return (
            f"{row['kind']} seed {row['seed']} {row['class']} {row['method']}: prediction {row['prediction']}, "
            f"success {row['success']} ({row['failure_reason']}), approach {row.get('approach_used')}"
        )

    def payload(self, run, log, prov: dict) -> dict:
        methods = list(run.methods)
        used = sorted(set(run.seeds))
        rows = [r for r in log.rows if r["seed"] in set(used) and r["method"] in methods]
        prov["seeds"] = used
        return {
            "benchmark": "table2",
            "provenance": prov,
            "config": run.config,
            **summarise(rows, methods, run.state["kinds"], run.state["targets"]),
            "failure_reasons": {m: failure_counts([r for r in rows if r["method"] == m]) for m in methods},
            "paper": {"paper_success_rate": 0.75, "image_only_success_rate_below": 0.05},
            "seeds": used,
            "trials": rows,
        }

    def finish(self, payload: dict, out: Path) -> dict:
        if payload["trials"]:
            chart(payload, out.with_suffix(".png"))
        return {k: payload[k] for k in ("per_kind_class", "overall", "approach")}


BENCHMARK = Table2()


def main(argv: list[str] | None = None) -> int:
    """The Table 2 command line: its arguments made into a :class:`benchmarks.runner.Spec` and run."""
    from benchmarks.runner import Judge, Spec, SpecError, run_spec
    from benchmarks.splits import SplitProtocolError

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--trials-per-class", type=int, default=20, help="trials per target class (default %(default)s)")
    p.add_argument("--max-scenes", type=int, default=80, help="scenes per kind at most (default %(default)s)")
    p.add_argument("--methods", default="paper,image_only", help="comma-separated method names")
    p.add_argument("--kinds", default=",".join(KINDS), help="comma-separated scene kinds")
    p.add_argument("--model", default=None, help="model JSON (default: the shipped one)")
    add_judge_arguments(p, grip_force=False)
    p.add_argument("--seed", type=int, default=0, help="offset of every scene seed (default %(default)s)")
    p.add_argument("--out", default="results/table2.json")
    args = p.parse_args(argv)
    if args.trials_per_class < 1 or args.max_scenes < 1 or args.seed < 0:
        p.error("--trials-per-class and --max-scenes must be >= 1, --seed >= 0")
    methods = tuple(m for m in args.methods.split(",") if m)
    options = {"model": args.model, "kinds": tuple(k for k in args.kinds.split(",") if k),
               "max_scenes": args.max_scenes}  # fmt: skip
    try:
        spec = Spec(
            "table2",
            "table2",
            "test",
            (args.robot,),
            methods,
            args.trials_per_class,
            args.seed,
            Judge(args.target),
            args.out,
            options=options,
        )
        run_spec(spec)
    except (SpecError, SplitProtocolError) as e:
        p.error(str(e))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
