"""How far ``geometric``'s completed target lies from the true shape, per class (validation split, no execution).

    python -m benchmarks.completion_error --robots katana_gripper --out results/completion_error_katana_gripper.json
    python -m benchmarks.completion_error --robots wam_barrett --trials-per-class 6 --seed 15000 \\
        --outcomes results/face_weight_katana_gripper_geometric_refined.trials.jsonl

Scenes: the trials of ``benchmarks.table1 --split validation`` (:func:`benchmarks.table1.trial_plan`: held-out
scenes of the training classes and ``--trials-per-class`` poses of each validation mesh at seed offset ``--seed``),
so that a Table 1 validation log of the same offset can be joined scene by scene. Never the test classes.

Per scene: the episode's observation with the target found by the planner's segmenter (``--target segmented``) or
given (``oracle``), :func:`grasp_opt.methods.geometric.complete_target` for the robot's hand with the default
:class:`~grasp_opt.methods.geometric.GeometricConfig` (what the rule searches its sections on), and the true
surface (:func:`sim.ideal_grasps.object_surface`, 3 mm samples; ground truth, for this benchmark only). Errors
(m, world frame; ``view`` is the horizontal direction from the camera to the true centre of mass, ``across`` the
horizontal direction normal to it):

- ``top_m``: the completion's highest point above the true top; ``top_q90_m``: the seen points' 90% height
  quantile above it (the extreme against a robust top);
- ``near_m``: how far the completion reaches nearer the camera than the object (its least extent along ``view``
  less the object's, negated); ``far_m``: how far it reaches beyond the object's back (negative: short of it);
- ``across_m``: the completion's width across the view less the object's;
- ``com_view_m``, ``com_across_m``, ``com_z_m``: the completion's centroid (the rule's centre of mass) less the
  true one, along ``view``, across it and in height;
- ``coverage``: the fraction of the true surface within 1 cm of a completion point.

Summaries per robot, per class and over all classes: the mean and the median of each signed error, the mean of
its absolute value. With ``--outcomes LOG`` (a Table 1 validation ``.trials.jsonl`` of the same robot, offset and
target), each row gets the trial's ``robust_success`` and the summary says, per error, its mean over the robust
successes and over the failures of the scenes that have a completion. Writes JSON (``--out``) with the provenance.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from benchmarks._common import add_validation_scene_arguments, environment, provenance, validation_trials, write_json

#: The signed errors of a row (m) that the summaries aggregate.
ERRORS = ("top_m", "top_q90_m", "near_m", "far_m", "across_m", "com_view_m", "com_across_m", "com_z_m")
#: A true surface sample within this of a completion point is covered (m).
COVER_RADIUS_M = 0.01


def completion_errors(
    completed: np.ndarray,
    seen: np.ndarray,
    truth: np.ndarray,
    truth_com: np.ndarray,
    camera_position: np.ndarray,
) -> dict:
    """The errors of a completion (``completed``, its ``seen`` points) against the true surface samples ``truth``
    and centre of mass ``truth_com`` seen from ``camera_position`` (all world, m): the fields of :data:`ERRORS`
    and ``coverage`` (see the module docstring)."""
    completed = np.asarray(completed, dtype=np.float64).reshape(-1, 3)
    seen = np.asarray(seen, dtype=np.float64).reshape(-1, 3)
    truth = np.asarray(truth, dtype=np.float64).reshape(-1, 3)
    if len(completed) == 0 or len(seen) == 0 or len(truth) == 0:
        raise ValueError("completion_errors needs points in the completion, the seen target and the true surface")
    d = np.asarray(truth_com, dtype=np.float64)[:2] - np.asarray(camera_position, dtype=np.float64)[:2]
    if np.linalg.norm(d) < 1e-9:
        raise ValueError("the camera stands straight above the object: no horizontal view direction")
    d /= np.linalg.norm(d)
    view, across = np.array([d[0], d[1], 0.0]), np.array([-d[1], d[0], 0.0])
    top = float(truth[:, 2].max())
    cv, tv = completed @ view, truth @ view
    ca, ta = completed @ across, truth @ across
    dcom = completed.mean(0) - np.asarray(truth_com, dtype=np.float64)
    dist, _ = cKDTree(completed).query(truth, k=1)
    return {
        "top_m": float(completed[:, 2].max() - top),
        "top_q90_m": float(np.quantile(seen[:, 2], 0.9) - top),
        "near_m": float(tv.min() - cv.min()),
        "far_m": float(cv.max() - tv.max()),
        "across_m": float(np.ptp(ca) - np.ptp(ta)),
        "com_view_m": float(dcom @ view),
        "com_across_m": float(dcom @ across),
        "com_z_m": float(dcom[2]),
        "coverage": float((dist <= COVER_RADIUS_M).mean()),
    }


def scene_row(robot_name: str, cls: str | None, mesh, seed: int, target: str) -> dict:
    """One validation scene: its observation, the rule's completion and its errors against the true shape."""
    from grasp_opt.methods.geometric import GeometricConfig, complete_target
    from grasp_opt.perception.cloud import PreparedCloud
    from sim.episode import Episode
    from sim.ideal_grasps import object_surface

    ep = Episode.start(robot_name, "single", seed, object_class=cls, mesh_object=mesh, target=target)
    cloud = PreparedCloud.from_observation(ep.observation)
    view = complete_target(cloud, ep.scene.robot, GeometricConfig())
    row = {
        "robot": robot_name,
        "class": ep.target.object_class,
        "seed": int(seed),
        "target": target,
        "segmentation": ep.record().get("segmentation"),
        "seen_points": 0 if view.seen is None else len(view.seen),
        "masked_median": view.masked_median,
        "mirror_offset_m": None if view.mirror is None else view.mirror.offset,
        "silhouette": view.silhouette is not None,
    }
    if view.completed is None or len(view.completed) == 0:
        return {**row, "completed": False}
    truth = object_surface(ep.scene)
    camera = ep.observation.transform_camera_to_world[:3, 3]
    errors = completion_errors(view.completed, view.seen, truth.points_world, truth.com_world, camera)
    return {**row, "completed": True, **errors}


def _stats(values) -> dict:
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if len(v) == 0:
        return {"n": 0}
    return {"n": len(v), "mean": float(v.mean()), "median": float(np.median(v)), "mean_abs": float(np.abs(v).mean())}


def summarise(rows: list[dict]) -> dict:
    """Per robot: per class and over ``all`` classes, each error's :func:`_stats` and the mean coverage; where rows
    carry ``robust_success``, per error the mean over robust successes and over failures (``by_outcome``)."""
    out: dict = {}
    for robot in sorted({r["robot"] for r in rows}):
        mine = [r for r in rows if r["robot"] == robot]
        per: dict = {}
        for cls in [*dict.fromkeys(r["class"] for r in mine), "all"]:
            sel = [r for r in mine if cls == "all" or r["class"] == cls]
            done = [r for r in sel if r["completed"]]
            entry = {
                "scenes": len(sel),
                "completed": len(done),
                **{k: _stats(r[k] for r in done) for k in ERRORS},
                "coverage": _stats(r["coverage"] for r in done),
            }
            judged = [r for r in done if r.get("robust_success") is not None]
            if judged:
                entry["by_outcome"] = {
                    k: {
                        "robust": _stats(r[k] for r in judged if r["robust_success"]),
                        "failed": _stats(r[k] for r in judged if not r["robust_success"]),
                    }
                    for k in (*ERRORS, "coverage")
                }
            per[cls] = entry
        out[robot] = per
    return out


def join_outcomes(rows: list[dict], log: Path) -> int:
    """Add each Table 1 trial's ``robust_success`` (and ``success``) from ``log`` to the row of the same robot, class
    and seed; returns how many rows were matched."""
    trials = {}
    for line in Path(log).read_text().splitlines():
        if line.strip():
            t = json.loads(line)
            trials[(t["robot"], t["class"], int(t["seed"]))] = t
    n = 0
    for r in rows:
        t = trials.get((r["robot"], r["class"], r["seed"]))
        if t is not None:
            r["robust_success"], r["success"] = bool(t["robust_success"]), bool(t["success"])
            n += 1
    return n


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robots", default="katana_gripper", help="comma-separated robots (default %(default)s)")
    add_validation_scene_arguments(p)
    p.add_argument("--target", choices=("segmented", "oracle"), default="segmented")
    p.add_argument("--outcomes", default=None, help="a Table 1 validation .trials.jsonl of the same scenes to join")
    p.add_argument("--out", default="results/completion_error.json")
    args = p.parse_args(argv)
    trials = validation_trials(p, args)

    robots = args.robots.split(",")
    prov = provenance(
        "validation",
        args.seed,
        [s for *_, s in trials],
        robots[0],
        None,
        args.target,
        robots=robots,
        run=f"completion_error/{args.robots}",
    )
    rows = []
    for robot in robots:
        for k, (cls, mesh_file, seed) in enumerate(trials):
            mesh = None if mesh_file is None else mesh_file.load()  # loaded once per process
            row = scene_row(robot, cls, mesh, seed, args.target)
            rows.append(row)
            tail = f"top {row['top_m'] * 100:+.1f} cm, far {row['far_m'] * 100:+.1f} cm" if row["completed"] else "none"
            print(
                f"[completion_error] {robot} {k + 1}/{len(trials)} {row['class']} seed {seed}: {tail}", file=sys.stderr
            )
    matched = join_outcomes(rows, Path(args.outcomes)) if args.outcomes else None
    payload = {
        "benchmark": "completion_error",
        "config": vars(args),
        "provenance": prov,
        "outcomes": None if args.outcomes is None else {"log": args.outcomes, "matched": matched},
        "summary": summarise(rows),
        "rows": rows,
        **environment(),
    }
    write_json(payload, args.out)
    s = payload["summary"]
    for robot, per in s.items():
        a = per["all"]
        print(robot, {k: round(a[k]["mean"] * 100, 2) for k in ERRORS if a[k]["n"]}, "cm (mean)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
