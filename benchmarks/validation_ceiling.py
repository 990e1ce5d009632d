"""The rule's grasps on the true shapes of Table 1's validation scenes: the ceiling a method is measured against there.

    python -m benchmarks.validation_ceiling --robot katana_gripper --seed 15000 \\
        --planner results/face_weight_katana_gripper_geometric_refined.trials.jsonl \\
        --out results/validation_ceiling_katana_gripper_offset15000.json

Scenes: the trials of ``benchmarks.table1 --split validation`` (:func:`benchmarks.table1.trial_plan`: held-out scenes
of the training classes and ``--trials-per-class`` poses of each validation mesh at seed offset ``--seed``). Never the
test classes: the test split's ceiling is ``benchmarks.harness_calibration --source rule``.

Per scene, arm mode: :func:`sim.ideal_grasps.ideal_grasp` (the section rule ``geometric`` shares, on the true surface;
ground truth, for this benchmark only) executed by the harness (``failure_reason`` ``no_ideal_grasp`` where the rule
finds none the arm reaches). So each row says whether a perfect perception would have let the rule hold the object:
the gap between it and a method's trial on the same scene is what perception (and the method's own choices) cost.
Rows are appended to ``<out>.trials.jsonl`` as scenes finish (a rerun continues where it stopped); progress goes to
stderr. With ``--planner LOG`` (a Table 1 validation ``.trials.jsonl`` of the same robot and offset), per class and
overall: the ideal grasps' and the method's lifts and robust successes, and the discordant scenes (the ideal holds
and the method does not, and the reverse). Writes JSON (``--out``) with the provenance.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from benchmarks._common import (
    add_validation_scene_arguments,
    environment,
    provenance,
    run_validation_scenes,
    validation_trials,
    write_json,
)


def no_ideal_grasp(exc: Exception) -> dict:
    """The record of an item the rule finds no ideal grasp for (``exc``: the ``SimError`` saying why)."""
    return {"success": False, "robust_success": False, "failure_reason": "no_ideal_grasp", "detail": str(exc)}


def executed_ideal(scene, index: int | None = None, **options) -> tuple[dict, object | None]:
    """The rule's ideal grasp of object ``index`` of ``scene`` (default the target; :func:`sim.ideal_grasps.ideal_grasp`
    with ``options``) executed in arm mode: the record's ``success``, ``robust_success`` and ``failure_reason``
    (``no_ideal_grasp`` with its ``detail`` where the rule finds none), and the grasp (None where none)."""
    from benchmarks.harness_calibration import execute
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasp

    try:
        grasp = ideal_grasp(scene, index, **options)
    except SimError as exc:
        return no_ideal_grasp(exc), None
    out = execute(scene, grasp, "arm")
    return {
        "success": bool(out.success),
        "robust_success": bool(out.robust_success),
        "failure_reason": out.failure_reason,
    }, grasp


def scene_row(robot, cls: str | None, mesh, seed: int) -> dict:
    """The rule's ideal grasp of one validation scene, executed in arm mode: its record."""
    from sim.scene import make_scene

    t0 = time.perf_counter()
    scene = make_scene("single", robot, seed=seed, object_class=cls, mesh_object=mesh)
    row = {"class": scene.objects[scene.target].spec.object_class, "seed": int(seed), "robot": robot.name}
    outcome, grasp = executed_ideal(scene)
    if grasp is not None:
        outcome["family"] = grasp.as_dict().get("family")
    return {**row, **outcome, "trial_s": time.perf_counter() - t0}


def _count(rows: list[dict], key: str) -> int:
    return int(sum(bool(r[key]) for r in rows))


def summarise(rows: list[dict], planner: dict | None = None) -> dict:
    """Per class (in the rows' order) and ``all``: scenes, the ideal grasps' lifts and robust successes and, with
    ``planner`` (rows keyed by class and seed), the method's on the same scenes and the robust discordance
    (``ideal_only``: the ideal grasp holds and the method does not; ``method_only``: the reverse)."""
    out: dict = {}
    for cls in [*dict.fromkeys(r["class"] for r in rows), "all"]:
        sel = [r for r in rows if cls == "all" or r["class"] == cls]
        entry = {
            "scenes": len(sel),
            "ideal_lifts": _count(sel, "success"),
            "ideal_robust": _count(sel, "robust_success"),
        }
        if planner is not None:
            both = [(r, planner[(r["class"], r["seed"])]) for r in sel if (r["class"], r["seed"]) in planner]
            entry.update(
                compared=len(both),
                method_lifts=int(sum(bool(p["success"]) for _, p in both)),
                method_robust=int(sum(bool(p["robust_success"]) for _, p in both)),
                ideal_only=int(sum(r["robust_success"] and not p["robust_success"] for r, p in both)),
                method_only=int(sum(p["robust_success"] and not r["robust_success"] for r, p in both)),
            )
        out[cls] = entry
    return out


def read_planner_log(path: Path, robot: str) -> tuple[dict, str | None]:
    """A Table 1 trial log's rows of ``robot`` keyed by (class, seed), and their method (None if mixed)."""
    rows = {}
    methods = set()
    for line in Path(path).read_text().splitlines():
        if line.strip():
            t = json.loads(line)
            if t.get("robot") == robot:
                rows[(t["class"], int(t["seed"]))] = t
                methods.add(t.get("method"))
    return rows, (methods.pop() if len(methods) == 1 else None)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="katana_gripper")
    add_validation_scene_arguments(p)
    p.add_argument("--planner", default=None, help="a Table 1 validation .trials.jsonl of the same scenes to compare")
    p.add_argument("--out", default="results/validation_ceiling.json")
    args = p.parse_args(argv)
    trials = validation_trials(p, args)
    from kinematics import load_robot
    from sim.trial_log import TrialLog

    robot = load_robot(args.robot)
    out = Path(args.out)
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("class", "seed"))
    rows = run_validation_scenes(
        trials,
        log,
        lambda cls, mesh, seed: scene_row(robot, cls, mesh, seed),
        lambda row: "robust" if row["robust_success"] else "lifted" if row["success"] else row["failure_reason"],
        "validation_ceiling",
    )
    planner, method = (None, None)
    if args.planner:
        planner, method = read_planner_log(Path(args.planner), robot.name)
    prov = provenance(
        "validation",
        args.seed,
        [s for *_, s in trials],
        robot.name,
        None,
        "oracle",
        run=f"validation_ceiling/{robot.name}",
    )
    payload = {
        "benchmark": "validation_ceiling",
        "config": vars(args),
        "provenance": prov,
        "method": method,
        "summary": summarise(rows, planner),
        "complete": len(rows) == len(trials),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    a = payload["summary"]["all"]
    print(json.dumps(a))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
