"""How far the hand may miss: the rule's grasps on the true shapes of Table 1's validation scenes, executed again with
the hand moved off them.

    python -m benchmarks.grasp_tolerance --robot katana_gripper --seed 16000 --trials-per-class 2 \\
        --out results/grasp_tolerance_katana_gripper_offset16000.json

Scenes: the trials of ``benchmarks.table1 --split validation`` (:func:`benchmarks.table1.trial_plan`) at seed offset
``--seed``, ``--trials-per-class`` of each class and validation mesh. Never the test classes.

Per scene, arm mode: :func:`sim.ideal_grasps.ideal_grasp` (the section rule ``geometric`` shares, on the true surface;
ground truth, for this benchmark only) executed as it is and, where it holds robustly, again with the hand's centre
moved by each of ``--offsets-mm`` (both signs) along three axes (world frame):

- ``closing``: the fingers' closing direction (the hand frame's y; horizontal for the rule's top-down grasps);
- ``across``: horizontal and normal to it;
- ``up``: world z (negative: deeper; the harness's guarded approach stops where the hand presses on something).

The hand's orientation and pre-shape are kept; the arm's joints are solved again by inverse kinematics
(:func:`kinematics.ik.solve_ik`, warm-started at the ideal grasp; ``failure_reason`` ``no_ik`` where the moved pose is
out of reach), the pre-grasp is the hand's stand-off back along the approach, and the path is the ideal grasp's with the
moved pre-grasp appended. ``moved_mm`` is how far the solved hand centre actually moved along the axis.

Per class and axis (over the scenes whose unmoved ideal grasp holds robustly): the robust success rate at each signed
offset, and the tolerance: per scene the largest offset at which the grasp holds robustly at both signs and at every
smaller offset (0 where it fails at the smallest), summarised by its median and least over the scenes. Beside the
completion's errors of ``benchmarks.completion_error``, the tolerance says how precisely a perception has to place
the hand for the rule's grasp to hold. Rows are appended to ``<out>.trials.jsonl`` as scenes finish (a rerun
continues where it stopped); progress goes to stderr. Writes JSON (``--out``) with the provenance.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from benchmarks._common import (
    add_validation_scene_arguments,
    environment,
    provenance,
    run_validation_scenes,
    validation_trials,
    write_json,
)

#: The axes the hand is moved along (see the module docstring), in the order they are run and reported.
AXES = ("closing", "across", "up")


def move_axes(transform_hand_to_world: np.ndarray) -> dict[str, np.ndarray]:
    """The unit directions (world) of :data:`AXES` for a hand pose: the closing axis (the hand frame's y; made
    horizontal where it is not vertical), the horizontal normal to it, and world z."""
    closing = np.array(transform_hand_to_world, dtype=np.float64)[:3, 1].copy()
    flat = np.array([closing[0], closing[1], 0.0])
    if np.linalg.norm(flat) > 1e-6:
        closing = flat
    closing /= np.linalg.norm(closing)
    up = np.array([0.0, 0.0, 1.0])
    across = np.cross(up, closing)
    if np.linalg.norm(across) < 1e-6:  # a vertical closing axis: across is then any horizontal direction
        across = np.array([1.0, 0.0, 0.0])
    return {"closing": closing, "across": across / np.linalg.norm(across), "up": up}


def _outcome(out) -> dict:
    return {
        "success": bool(out.success),
        "robust_success": bool(out.robust_success),
        "failure_reason": out.failure_reason,
    }


def _moved_trial(scene, grasp, direction: np.ndarray, offset_m: float) -> dict:
    """The ideal ``grasp`` with its hand centre moved ``offset_m`` along ``direction`` (world), executed in arm
    mode: its outcome and how far the solved hand moved along ``direction`` (mm)."""
    from grasp_opt import GraspPlan
    from kinematics.ik import solve_ik
    from sim.harness import run_trial

    robot = scene.robot
    hand = grasp.theta[robot.n_arm :]
    T = np.array(grasp.transform_hand_to_world, dtype=np.float64)
    T[:3, 3] += offset_m * direction
    ik = solve_ik(robot, T, hand=hand, theta_init=grasp.theta)
    ik_pre = None
    if ik.success:
        ik_pre = solve_ik(robot, robot.metadata.transform_pregrasp_to_world(T), hand=hand, theta_init=ik.theta)
    if not ik.success or not ik_pre.success:
        return {"success": False, "robust_success": False, "failure_reason": "no_ik", "moved_mm": None}
    reached = robot.hand_pose(ik.theta)
    moved = float((reached[:3, 3] - grasp.transform_hand_to_world[:3, 3]) @ direction) * 1000.0
    path = np.vstack([grasp.path, ik_pre.theta[: robot.n_arm]])
    out = run_trial(scene, GraspPlan(ik.theta, ik_pre.theta, path, reached), mode="arm")
    return {**_outcome(out), "moved_mm": moved}


def scene_row(robot, cls: str | None, mesh, seed: int, offsets_m: tuple[float, ...]) -> dict:
    """One validation scene: the rule's ideal grasp executed as it is and, where it holds robustly, moved by each
    of ``offsets_m`` (m, both signs) along each of :data:`AXES` (``moves``: one record per axis and signed offset)."""
    from benchmarks.harness_calibration import execute
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasp
    from sim.scene import make_scene

    t0 = time.perf_counter()
    scene = make_scene("single", robot, seed=seed, object_class=cls, mesh_object=mesh)
    row = {"class": scene.objects[scene.target].spec.object_class, "seed": int(seed), "robot": robot.name}
    try:
        grasp = ideal_grasp(scene)
    except SimError as exc:
        failed = {"success": False, "robust_success": False, "failure_reason": "no_ideal_grasp", "detail": str(exc)}
        return {**row, **failed, "moves": [], "trial_s": time.perf_counter() - t0}
    row.update(_outcome(execute(scene, grasp, "arm")))
    moves = []
    if row["robust_success"]:
        for axis, direction in move_axes(grasp.transform_hand_to_world).items():
            for d in offsets_m:
                for sign in (-1.0, 1.0):
                    trial = _moved_trial(scene, grasp, direction, sign * d)
                    moves.append({"axis": axis, "offset_mm": round(sign * d * 1000.0, 3), **trial})
    return {**row, "moves": moves, "trial_s": time.perf_counter() - t0}


def scene_tolerance(row: dict, axis: str, offsets_mm: list[float]) -> float | None:
    """The largest of ``offsets_mm`` (ascending, positive) at which the scene's grasp moved along ``axis`` holds
    robustly at both signs and at every smaller offset; 0 where it fails at the smallest; None for a scene whose
    unmoved grasp does not hold robustly (or whose moves along ``axis`` are missing)."""
    if not row.get("robust_success"):
        return None
    held = {}
    for m in row["moves"]:
        if m["axis"] == axis:
            held[round(abs(m["offset_mm"]), 3)] = held.get(round(abs(m["offset_mm"]), 3), True) and m["robust_success"]
    if any(round(d, 3) not in held for d in offsets_mm):
        return None
    best = 0.0
    for d in offsets_mm:
        if not held[round(d, 3)]:
            break
        best = d
    return best


def summarise(rows: list[dict], offsets_mm: list[float]) -> dict:
    """Per class (in the rows' order) and ``all``: the scenes, the ideal grasps' lifts and robust successes, and per
    axis the robust success rate at each signed offset over the robustly held scenes and the tolerance (mm: median
    and least over them; None without such a scene)."""
    offsets_mm = sorted(offsets_mm)
    out: dict = {}
    for cls in [*dict.fromkeys(r["class"] for r in rows), "all"]:
        sel = [r for r in rows if cls == "all" or r["class"] == cls]
        held = [r for r in sel if r["robust_success"]]
        entry = {
            "scenes": len(sel),
            "ideal_lifts": int(sum(bool(r["success"]) for r in sel)),
            "ideal_robust": len(held),
            "axes": {},
        }
        for axis in AXES:
            rates = {}
            for signed in sorted([-d for d in offsets_mm] + offsets_mm):  # from the most negative up
                ms = [m for r in held for m in r["moves"] if m["axis"] == axis and m["offset_mm"] == signed]
                rates[f"{signed:+g}"] = float(np.mean([m["robust_success"] for m in ms])) if ms else None
            tol = [t for t in (scene_tolerance(r, axis, offsets_mm) for r in held) if t is not None]
            entry["axes"][axis] = {
                "robust_rate": rates,
                "tolerance_mm_median": float(np.median(tol)) if tol else None,
                "tolerance_mm_least": float(min(tol)) if tol else None,
            }
        out[cls] = entry
    return out


def _offsets(text: str) -> list[float]:
    try:
        values = sorted({float(v) for v in text.split(",") if v.strip()})
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--offsets-mm takes positive millimetres, comma-separated; got {text!r}"
        ) from None
    if not values or not all(np.isfinite(v) and 0.0 < v <= 50.0 for v in values):
        raise argparse.ArgumentTypeError(f"--offsets-mm takes millimetres in (0, 50], comma-separated; got {text!r}")
    return values


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="katana_gripper")
    add_validation_scene_arguments(p)
    p.add_argument(
        "--offsets-mm", type=_offsets, default=[5.0, 10.0, 15.0], help="offsets, mm, comma-separated (default 5,10,15)"
    )
    p.add_argument("--out", default="results/grasp_tolerance.json")
    args = p.parse_args(argv)
    trials = validation_trials(p, args)
    from kinematics import load_robot
    from sim.trial_log import TrialLog

    robot = load_robot(args.robot)
    out = Path(args.out)
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("class", "seed"))
    offsets_m = tuple(d / 1000.0 for d in args.offsets_mm)
    for r in log.rows:  # a log is continued only with the offsets it was written with
        if r.get("moves") and sorted({abs(m["offset_mm"]) for m in r["moves"]}) != args.offsets_mm:
            p.error(f"{log.path} was written with other --offsets-mm; give another --out or the same offsets")

    def describe(row: dict) -> str:
        held = sum(m["robust_success"] for m in row["moves"])
        return f"robust, {held}/{len(row['moves'])} moves held" if row["robust_success"] else row["failure_reason"]

    rows = run_validation_scenes(
        trials,
        log,
        lambda cls, mesh, seed: scene_row(robot, cls, mesh, seed, offsets_m),
        describe,
        "grasp_tolerance",
    )
    prov = provenance(
        "validation",
        args.seed,
        [s for *_, s in trials],
        robot.name,
        None,
        "oracle",
        run=f"grasp_tolerance/{robot.name}/{','.join(f'{d:g}' for d in args.offsets_mm)}",
    )
    payload = {
        "benchmark": "grasp_tolerance",
        "config": vars(args),
        "provenance": prov,
        "summary": summarise(rows, args.offsets_mm),
        "complete": len(rows) == len(trials),
        "trials": rows,
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps({a: payload["summary"]["all"]["axes"][a]["tolerance_mm_median"] for a in AXES}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
