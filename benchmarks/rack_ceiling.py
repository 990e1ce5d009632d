"""The rule's grasps on the true shapes of the validation dishwasher racks: the ceiling Table 3 is measured against.

    python -m benchmarks.rack_ceiling --seed 150 --racks 10 --out results/rack_ceiling_katana_gripper_offset150.json

Racks: the validation racks of ``benchmarks.table3 --split validation`` (plates and bowls only, seeds from
:data:`benchmarks.table3.VALIDATION_RACK_SEED_BASE` plus ``--seed``), the Katana at the table scenes' mount. Never the
test racks. Each item of each rack in turn is the target, in the rack as built (every other item still in it, as in
the first round of an unloading). Per item, arm mode: :func:`sim.ideal_grasps.ideal_grasp` on the true surface with
the families ``geometric`` has (its section grasps, then, where none of those passes, its wall pinches) and the
half-turn twins, executed by the harness (``failure_reason`` ``no_ideal_grasp`` where the rule finds none the arm
reaches). So each row says whether a perfect perception would have let the rule's families take the item; the
harness calibration's ideal grasps (the section rule alone) find none for a standing plate. The first grasp that
passes the checks is not the only one: ``--tries K`` executes up to K of them per item (the wall pinches as
``geometric`` places them, then centred on the gripped part) and asks whether any lifts it, a bound on what
choosing among the families' grasps could reach. The ideal's checks hold the table and the item alone unless
``--scene-obstacles`` adds the rack and the other items. Rows are appended to
``<out>.trials.jsonl`` as items finish (a rerun continues where it stopped); progress goes to stderr. Writes JSON
(``--out``) with the provenance: per class and overall, the items and the ideal grasps' lifts and robust successes.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

from benchmarks._common import environment, provenance, write_json
from benchmarks.validation_ceiling import executed_ideal, no_ideal_grasp, summarise

ROBOT = "katana_gripper"  # Table 3's robot


def item_row(base, item: int, tries: int = 1, scene_obstacles: bool = False) -> dict:
    """The rule's ideal grasp (section grasps, then wall pinches; the half-turn twins) of ``item`` of the rack
    ``base`` (every item in place), executed in arm mode: its record. With ``tries`` > 1, up to that many of the
    grasps that pass the ideal's checks are executed (:func:`sim.ideal_grasps.ideal_grasps`; the wall pinches as
    ``geometric`` places them, then centred on the gripped part, ``WallGraspConfig.centre_on_grip``, every one of
    them tried in IK): ``success`` and ``robust_success`` say whether any of them lifted (held robustly), ``tried``
    lists each one's outcome. With ``scene_obstacles``, the ideal's checks hold the rack and the other items too."""
    from benchmarks.harness_calibration import execute
    from benchmarks.table3 import rack_scene
    from grasp_opt import WallGraspConfig
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasps

    t0 = time.perf_counter()
    scene = rack_scene(base, list(range(len(base.objects))), item)
    row = {"class": scene.objects[item].spec.object_class, "item": int(item), "robot": scene.robot.name}
    if tries == 1:
        outcome, grasp = executed_ideal(
            scene, item, half_turn_twins=True, wall_pinches=True, scene_obstacles=scene_obstacles
        )
        if grasp is not None:
            outcome["kind"] = grasp.kind
        return {**row, **outcome, "trial_s": time.perf_counter() - t0}
    try:
        grasps = ideal_grasps(
            scene,
            item,
            tries,
            half_turn_twins=True,
            wall_pinches=True,
            wall_max_ik=None,
            wall_config=(WallGraspConfig(), WallGraspConfig(centre_on_grip=True)),
            scene_obstacles=scene_obstacles,
        )
    except SimError as exc:
        return {**row, **no_ideal_grasp(exc), "tried": [], "trial_s": time.perf_counter() - t0}
    tried = []
    for g in grasps:
        out = execute(scene, g, "arm")
        tried.append(
            {
                "kind": g.kind,
                "success": bool(out.success),
                "robust_success": bool(out.robust_success),
                "failure_reason": out.failure_reason,
            }
        )
    lifted = [t for t in tried if t["success"]]
    outcome = {
        "success": bool(lifted),
        "robust_success": any(t["robust_success"] for t in tried),
        "failure_reason": None if lifted else tried[0]["failure_reason"],
        "kind": (lifted or tried)[0]["kind"],
        "tried": tried,
    }
    return {**row, **outcome, "trial_s": time.perf_counter() - t0}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seed", type=int, default=0, help="validation rack seed offset, as benchmarks.table3's")
    p.add_argument("--racks", type=int, default=10, help="racks from the offset (default %(default)s)")
    p.add_argument("--max-items", type=int, default=None, help="at most this many items per rack (default: all)")
    p.add_argument(
        "--tries",
        type=int,
        default=1,
        help="grasps executed per item (default %(default)s: the ideal grasp alone); more: whether any of the "
        "first TRIES that pass the ideal's checks lifts it (the wall pinches also centred on the gripped part)",
    )
    p.add_argument("--out", default="results/rack_ceiling.json")
    p.add_argument(
        "--scene-obstacles",
        action="store_true",
        help="check the ideal's arm, pre-shape and path against the rack and the other items too (default: the "
        "table and the item alone)",
    )
    args = p.parse_args(argv)
    if args.racks < 1 or args.tries < 1 or (args.max_items is not None and args.max_items < 1):
        p.error("--racks, --tries and --max-items must be at least 1")
    from benchmarks.table3 import VALIDATION_KINDS, VALIDATION_RACK_SEED_BASE
    from kinematics import load_robot
    from sim.scene import make_scene
    from sim.trial_log import TrialLog

    robot = load_robot(ROBOT)
    out = Path(args.out)
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "item"))
    for r in log.rows:  # a log is continued only by the run that made it: the same --tries and --scene-obstacles
        tries = r.get("tries", 1 if "tried" not in r else None)  # rows before the field: more than 1 where "tried"
        obstacles = bool(r.get("scene_obstacles", False))
        same_tries = tries == args.tries or (tries is None and args.tries > 1)
        if obstacles != args.scene_obstacles or not same_tries:
            said = "more than 1" if tries is None else tries
            p.error(
                f"{log.path} was made with --tries {said}{' --scene-obstacles' if obstacles else ''}; these "
                "arguments ask for another run: give it another --out"
            )
    seeds = [VALIDATION_RACK_SEED_BASE + args.seed + k for k in range(args.racks)]
    wanted = set()
    for k, seed in enumerate(seeds):
        base = make_scene("dishwasher", robot, seed=seed, kinds=VALIDATION_KINDS, mount_raise_m=0.0)
        items = range(len(base.objects) if args.max_items is None else min(args.max_items, len(base.objects)))
        for item in items:
            wanted.add((seed, item))
            if log.done(seed=seed, item=item):
                continue
            mode = {"tries": args.tries, "scene_obstacles": args.scene_obstacles}
            row = {"seed": seed, **mode, **item_row(base, item, args.tries, args.scene_obstacles)}
            log.append(row)
            said = "robust" if row["robust_success"] else "lifted" if row["success"] else row["failure_reason"]
            print(
                f"[rack_ceiling] rack {k + 1}/{len(seeds)} seed {seed} item {item} {row['class']}: {said}",
                file=sys.stderr,
            )
    rows = [r for r in log.rows if (r["seed"], r["item"]) in wanted]
    prov = provenance("validation", args.seed, seeds, ROBOT, None, "oracle", run=f"rack_ceiling/{ROBOT}")
    payload = {
        "benchmark": "rack_ceiling",
        "robot": ROBOT,
        "config": vars(args),
        "provenance": prov,
        "summary": summarise(rows),
        "kinds": dict(sorted(Counter(r.get("kind") or "none" for r in rows).items())),
        "complete": len(rows) == len(wanted),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(payload["summary"]["all"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
