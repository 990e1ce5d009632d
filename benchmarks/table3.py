"""The paper's Table 3: unloading a dishwasher rack with katana_gripper, one item at a time.

    python -m benchmarks.table3 --racks 10 --out results/table3.json
    python -m benchmarks run table3_test --seed-offset N    # the spec (benchmarks/specs/table3_test.py)
    python -m benchmarks run table3_validation               # plates and bowls only (the validation split)

A rack (``dishwasher`` scene: three or more plates, bowls and mugs) is unloaded in rounds: re-observe the rack, take
the remaining items in turn as the target (named by a click and found by the planner's segmenter, ``--target
segmented``, the default, or its ground-truth mask, ``--target oracle``; the middle plate first, then the others in
scene order, items that failed twice left out), plan, and execute the first item that gets a plan (arm mode, the
planned path from home). A lifted item is removed from the rack and the next round starts; a failed one stays and
counts one failure. Unloading stops when the rack is empty, when no remaining item gets a plan, or after
``--max-rounds`` rounds.

The robot stands on the table scenes' mount unless option ``mount_raise_m`` (the ``dishwasher`` kind's, m) stands it
higher, as STAIR 1 carried its arm above the rack.

Every round starts from the rack as it settled when it was made, minus the removed items: the harness does not
hand back where a failed attempt left the other items, so a knocked item is put back (this flatters the
method slightly where an attempt disturbs its neighbours). Each executed attempt is one
:class:`sim.episode.Episode` (built on the round's scene) and one row in ``<out>.trials.jsonl``
(:class:`sim.trial_log.TrialLog`, key rack seed + round); a rerun replays the logged rounds and continues.
Reported: success per class (attempts executed; the paper: 85% plates, 75% bowls, 60% mugs), prediction per
class (an item got a plan when it was tried), the executed grasps' families per class (:mod:`sim.grasp_family`),
items unloaded per rack.

Splits: ``test`` racks (seeds from :data:`SEED_BASE`) hold plates, bowls and mugs, as the paper's; ``validation``
racks (seeds from :data:`VALIDATION_RACK_SEED_BASE`, which no other experiment uses) hold plates and bowls only
(:data:`VALIDATION_KINDS`, the training classes: the mug is a test class), the place to choose on.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from benchmarks._common import add_judge_arguments, check_judge_arguments, hold_option, save_figure
from benchmarks.splits import VALIDATION_SEED_BASE
from benchmarks.table2 import approach_fields

CLASSES = ("plate", "bowl", "mug")
PAPER = {"plate": 0.85, "bowl": 0.75, "mug": 0.60}
SEED_BASE = 70_000  # the test racks
#: The validation racks' seeds start here (``benchmarks.splits.VALIDATION_SEED_BASE`` + 70_000).
VALIDATION_RACK_SEED_BASE = VALIDATION_SEED_BASE + 70_000
#: The items of a validation rack (the ``dishwasher`` kind's ``kinds``): training classes only.
VALIDATION_KINDS = ("plate", "bowl")
MAX_FAILURES_PER_ITEM = 2


def rack_scene(base, keep: list[int], target: int):
    """``base`` (a settled scene) with only the objects ``keep`` (original indices) and ``target`` (an original
    index in ``keep``) as the target; MuJoCo models rebuilt."""
    objects = [dataclasses.replace(base.objects[i]) for i in keep]
    return dataclasses.replace(base, objects=objects, target=keep.index(target), _models={})


def unload_rack(
    robot,
    seed: int,
    method: str,
    log,
    max_rounds: int,
    model=None,
    target: str = "segmented",
    grip_force=None,
    kinds: tuple[str, ...] | None = None,
    mount_raise_m: float | None = None,
    hold: str | None = None,
) -> dict:
    """Unload one rack (see the module text); returns its summary. Logged rounds are replayed, not rerun.
    ``grip_force`` (N): the hand's stall force in the judge (None: hand.json's). ``kinds``: the rack's item kinds
    (the ``dishwasher`` scene kind's option; None: plates, bowls and mugs). ``mount_raise_m``: how much higher the
    robot stands than on the table scenes (the kind's option; None: its default,
    :data:`sim.scene_kinds.dishwasher.MOUNT_RAISE_M`). ``hold``: how the fingers hold after closing
    (:attr:`sim.trial.TrialConfig.hold`; None: the hand metadata's)."""
    from sim.episode import Episode, target_observation
    from sim.harness import TrialConfig
    from sim.scene import make_scene

    base = make_scene("dishwasher", robot, seed=seed, kinds=kinds, mount_raise_m=mount_raise_m)
    n = len(base.objects)
    remaining = list(range(n))
    failures = dict.fromkeys(range(n), 0)
    unplannable_tries: dict[int, int] = dict.fromkeys(range(n), 0)
    planner = None
    stop = "rack empty"
    for rnd in range(max_rounds):
        if not remaining:
            break
        logged = log.select(rack_seed=seed, round=rnd, method=method)
        if logged:
            row = logged[0]
        else:
            row = None
            order = [i for i in remaining if failures[i] < MAX_FAILURES_PER_ITEM]
            if not order:
                stop = f"every remaining item failed {MAX_FAILURES_PER_ITEM} times"
                break
            for item in order:
                scene = rack_scene(base, remaining, item)
                obs, truth = scene.observe(seed=1000 * rnd + item)
                obs, seg = target_observation(obs, truth, target)
                ep = Episode(scene, obs, truth, _planner=planner, target_source=target, segmentation=seg)
                t = time.perf_counter()
                ep.plan(seed=seed + rnd, method=method, model=model)
                planner = ep.planner()
                if not ep.result.ok:
                    unplannable_tries[item] += 1
                    continue
                ep.execute(mode="arm", config=TrialConfig(grip_force=grip_force, hold=hold))
                row = ep.record()
                row.update(**approach_fields(ep.result))
                row.update(
                    rack_seed=seed,
                    round=rnd,
                    item=item,
                    items_in_rack=len(remaining),
                    unplanned_before=[i for i in order[: order.index(item)]],
                    trial_s=time.perf_counter() - t,
                )
                log.append(row)
                break
            if row is None:
                stop = "no remaining item gets a plan"
                break
        item = int(row["item"])
        if row["success"]:
            remaining.remove(item)
        else:
            failures[item] += 1
    else:
        stop = "max rounds"
    classes = [o.spec.object_class for o in base.objects]
    return {
        "rack_seed": seed,
        "items": n,
        "classes": classes,
        "unloaded": n - len(remaining),
        "left": [classes[i] for i in remaining],
        "stop": stop,
        "unplannable_tries": {classes[i] + f"_{i}": unplannable_tries[i] for i in range(n)},
    }


def summarise(rows: list[dict], racks: list[dict]) -> dict:
    """Per class (:data:`CLASSES`) the attempts executed, their success rates and grasp families (``families``,
    :func:`sim.trial_log.family_counts`, where the rows name them) and the items unloaded; over the racks the items
    unloaded per rack and the racks emptied; over all attempts the success rate and the families."""
    from sim.trial_log import family_counts

    per_class = {}
    for c in CLASSES:
        att = [r for r in rows if r["class"] == c]
        per_class[c] = {
            "attempts": len(att),
            "success_rate": float(np.mean([r["success"] for r in att])) if att else float("nan"),
            "strict_success_rate": float(np.mean([r["strict_success"] for r in att])) if att else float("nan"),
            "items": sum(rk["classes"].count(c) for rk in racks),
            "unloaded": sum(rk["classes"].count(c) - rk["left"].count(c) for rk in racks),
            "paper_success_rate": PAPER[c],
        }
        items = per_class[c]["items"]
        per_class[c]["unloaded_fraction"] = per_class[c]["unloaded"] / items if items else float("nan")
        families = family_counts(att)
        if families:
            per_class[c]["families"] = families
    families = family_counts(rows)
    return {
        "per_class": per_class,
        "items_unloaded_per_rack": float(np.mean([rk["unloaded"] for rk in racks])) if racks else float("nan"),
        "items_per_rack": float(np.mean([rk["items"] for rk in racks])) if racks else float("nan"),
        "racks_emptied": sum(rk["unloaded"] == rk["items"] for rk in racks),
        "attempts": len(rows),
        "success_rate": float(np.mean([r["success"] for r in rows])) if rows else float("nan"),
        **({"families": families} if families else {}),
    }


def chart(payload: dict, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = payload["per_class"]
    x = np.arange(len(CLASSES))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.bar(x - 0.2, [per[c]["success_rate"] * 100 for c in CLASSES], 0.4, label="success (this work)")
    ax.bar(x + 0.2, [PAPER[c] * 100 for c in CLASSES], 0.4, label="paper", alpha=0.5)
    ax.set_xticks(x, [f"{c}\n({per[c]['attempts']} attempts)" for c in CLASSES])
    ax.set_ylim(0, 100)
    ax.set_ylabel("%")
    ax.set_title(
        f"Table 3 (dishwasher, katana_gripper): {payload['items_unloaded_per_rack']:.2f} of "
        f"{payload['items_per_rack']:.2f} items unloaded per rack",
        fontsize=9,
    )
    ax.legend(fontsize=8)
    return save_figure(fig, out)


class Table3:
    """Table 3 as a runner benchmark (:mod:`benchmarks.runner`): one run per robot and method; a unit is one rack
    (``trials_per_unit`` racks), unloaded round by round, each executed attempt one row keyed by rack seed, round
    and method (a logged round is replayed, not rerun). Split ``test`` (plates, bowls, mugs; seeds from
    :data:`SEED_BASE`) or ``validation`` (plates and bowls; seeds from :data:`VALIDATION_RACK_SEED_BASE`); no paired
    comparison (racks diverge after the first round). Options: ``model`` (a model JSON; None: the shipped one),
    ``max_rounds`` per rack, ``mount_raise_m`` (the ``dishwasher`` kind's), ``hold`` (how the fingers hold after
    closing, :attr:`sim.trial.TrialConfig.hold`; None: the hand metadata's: an ablation of the judge's finger drive)."""

    name = "table3"
    key_fields = ("rack_seed", "round", "method")
    pair_fields = None
    together = False
    guarded = True
    options = {"model": None, "max_rounds": 8, "mount_raise_m": None, "hold": None}

    def prepare(self, spec, robot_name: str, methods, out: Path):
        from benchmarks.runner import Prepared, SpecError
        from grasp_opt import GraspModel, get_method
        from kinematics import load_robot

        o = {**self.options, **spec.options}
        if spec.split not in ("test", "validation"):
            raise SpecError(f"Table 3's racks are of the test or validation split; got split {spec.split!r}")
        if o["max_rounds"] < 1:
            raise SpecError("option max_rounds must be >= 1")
        (method,) = methods
        try:
            get_method(method)
        except ValueError as e:
            raise SpecError(str(e)) from None
        robot = load_robot(robot_name)
        model = GraspModel.load(o["model"]) if o["model"] else None
        grip = spec.judge.grip_force
        validation = spec.split == "validation"
        first = (VALIDATION_RACK_SEED_BASE if validation else SEED_BASE) + spec.seed_offset
        rack_seeds = [first + k for k in range(spec.trials_per_unit)]
        kinds = VALIDATION_KINDS if validation else None
        mount = o["mount_raise_m"]
        if mount is not None and (isinstance(mount, bool) or not isinstance(mount, int | float) or mount < 0):
            raise SpecError(f"option mount_raise_m must be a number of metres >= 0 or None; got {mount!r}")
        hold = hold_option(o["hold"])
        run_id = f"{robot.name}/{method}/{spec.judge.target}/model={o['model']}/grip={grip}"
        if mount is not None:
            run_id += f"/mount={mount:g}"
        if hold is not None:
            run_id += f"/hold={hold}"
        config = {"robot": robot_name, "racks": spec.trials_per_unit, "method": method, "model": o["model"],
                  "max_rounds": o["max_rounds"], "target": spec.judge.target, "grip_force": grip,
                  "seed": spec.seed_offset, "split": spec.split, "kinds": list(kinds) if kinds else None,
                  "mount_raise_m": mount, "hold": hold, "out": str(out)}  # fmt: skip
        state = {"model": model, "max_rounds": o["max_rounds"], "grip_force": grip, "rack_seeds": rack_seeds,
                 "racks": {}, "kinds": kinds, "mount_raise_m": mount, "hold": hold}  # fmt: skip
        return Prepared(
            robot,
            (method,),
            run_id,
            rack_seeds,
            len(rack_seeds),
            o["model"],
            spec.judge.target,
            {"grip_force": grip},
            config,
            state,
        )

    def units(self, run, log):
        return run.state["rack_seeds"]

    def run_unit(self, run, unit, log) -> None:
        st = run.state
        st["racks"][unit] = unload_rack(
            run.robot,
            unit,
            run.methods[0],
            log,
            st["max_rounds"],
            st["model"],
            run.target,
            st["grip_force"],
            st["kinds"],
            st["mount_raise_m"],
            st["hold"],
        )

    def describe(self, run, row: dict, log) -> str:
        return (
            f"rack {row['rack_seed']} round {row['round']}: {row['class']} (item {row['item']} of "
            f"{row['items_in_rack']}) success {row['success']} ({row['failure_reason']})"
        )

    def payload(self, run, log, prov: dict) -> dict:
        racks = [run.state["racks"][s] for s in run.state["rack_seeds"] if s in run.state["racks"]]
        seeds = {rk["rack_seed"] for rk in racks}
        rows = [r for r in log.select(method=run.methods[0]) if r["rack_seed"] in seeds]
        return {
            "benchmark": "table3",
            "config": run.config,
            "provenance": prov,
            **summarise(rows, racks),
            "racks": racks,
            "paper": PAPER,
            "trials": rows,
        }

    def finish(self, payload: dict, out: Path) -> dict:
        if payload["trials"]:
            chart(payload, out.with_suffix(".png"))
        return {k: payload[k] for k in ("per_class", "items_unloaded_per_rack", "racks_emptied")}


BENCHMARK = Table3()


def main(argv: list[str] | None = None) -> int:
    """The Table 3 command line: its arguments made into a :class:`benchmarks.runner.Spec` and run."""
    from benchmarks.runner import Judge, Spec, SpecError, run_spec
    from benchmarks.splits import SplitProtocolError

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="katana_gripper")
    p.add_argument("--racks", type=int, default=10, help="racks to unload (default %(default)s)")
    p.add_argument("--method", default="paper")
    p.add_argument("--model", default=None, help="model JSON (default: the shipped one)")
    p.add_argument("--max-rounds", type=int, default=8, help="rounds per rack at most (default %(default)s)")
    p.add_argument(
        "--mount-raise-m",
        type=float,
        default=None,
        help="how much higher the robot stands than on the table scenes (m; default: the dishwasher's, 0)",
    )
    add_judge_arguments(p, grip_force=True)
    p.add_argument("--seed", type=int, default=0, help="offset of every rack seed (default %(default)s)")
    p.add_argument(
        "--split",
        choices=("test", "validation"),
        default="test",
        help="test racks (plates, bowls, mugs) or validation racks (plates, bowls) (default %(default)s)",
    )
    p.add_argument("--out", default="results/table3.json")
    args = p.parse_args(argv)
    if args.racks < 1 or args.max_rounds < 1 or args.seed < 0:
        p.error("--racks and --max-rounds must be >= 1, --seed >= 0")
    check_judge_arguments(p, args)
    try:
        spec = Spec(
            "table3",
            "table3",
            args.split,
            (args.robot,),
            (args.method,),
            args.racks,
            args.seed,
            Judge(args.target, args.grip_force),
            args.out,
            options={"model": args.model, "max_rounds": args.max_rounds, "mount_raise_m": args.mount_raise_m},
        )
        run_spec(spec)
    except (SpecError, SplitProtocolError) as e:
        p.error(str(e))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
