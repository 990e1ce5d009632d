"""Calibrate the judge: best-case grasps from ground truth must lift (docs/harness.md).

    python -m benchmarks.harness_calibration --robot wam_barrett --candidates 32
    python -m benchmarks.harness_calibration --robot wam_barrett --source rule
    python -m benchmarks run harness_calibration    # the spec: both robots, sampled

For every object class (the 3 training classes, the 13 novel ones and the extras mug and rock), ``--poses``
random poses (``single`` scenes, seed = 1000 * (class index + 1) + pose index) and two best-case sources:

- ``--source sampled`` (the default; independent of every method): :func:`sim.sampled_grasps.best_of_n`, the
  ``--candidates`` grasps sampled around the true object (antipodal pairs, approaches from above; no section
  rule), each executed in floating mode: the scene's floating result is the best of them (lifted when any
  lifts; robust when any is a robust success); its arm result is the arm-mode trial of the first floating
  success (robust ones first) that has IK and a collision-free path (re-aimed about the closing axis where
  the arm reaches only another approach). Results: ``results/harness_calibration_sampled_<robot>.json``.
- ``--source rule``: :func:`sim.ideal_grasps.ideal_grasp`, the section rule the planner's ``geometric`` method
  shares (so no independent check of that method), the same grasp in floating and in arm mode. Results:
  ``results/harness_calibration_<robot>.json``. A sampled run's table shows the rule's successes beside its
  own where the rule's log (``--rule-out``) holds the same scenes.

Reported per class and mode: success (lift) and robust success (lift, hold and the 6-direction 1 g
disturbance), strict success, failure reasons; per class the physical limits measured on every pose (least
horizontal width of the whole object and of its narrowest part against the hand's opening, weight against
friction x total grip force). Exclusions (the hand cannot grasp the class): a class whose best-case grasps lift
less than the target in floating mode and whose poses mostly have a physical reason: for ``sampled``, no part
of the object fits the hand's opening (every part's least horizontal width above it) or too heavy (weight
above friction x total grip force); for ``rule`` (as before), the whole object wider than the opening or too
heavy. A class the hand lifts is never excluded. Targets: at least 90% in each mode over the graspable
classes; at most two classes excluded.

The provenance records split ``validation`` for a run of training classes only and ``test`` when a novel class
is among the scenes (the calibration runs no method, so the test-split guard is not applied), the seeds, the
source and the candidates. Rows are appended to ``<out>.trials.jsonl`` as scenes finish; a rerun continues
where it stopped (delete the log to start over). Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import inspect
import json
import time
from pathlib import Path

import numpy as np

MODES = ("floating", "arm")
SOURCES = ("sampled", "rule")
TARGET_SUCCESS = 0.9
MAX_EXCLUDED = 2
DEFAULT_CANDIDATES = 32


def all_classes() -> list[str]:
    from sim.objects import EXTRA_CLASSES, NOVEL_CLASSES, TRAINING_CLASSES

    return [*TRAINING_CLASSES, *NOVEL_CLASSES, *EXTRA_CLASSES]


def known_classes() -> list[str]:
    """Every class the calibration can run, in seed order: :func:`all_classes` (the default), then the
    validation-only shapes (``sim.objects.VALIDATION_CLASSES``, run only when named)."""
    from sim.objects import VALIDATION_CLASSES

    return [*all_classes(), *VALIDATION_CLASSES]


def execute(scene, grasp, mode: str, strip_path=None):
    """Run the harness on an :class:`sim.ideal_grasps.IdealGrasp` with whichever ``run_trial`` API is present
    (a :class:`grasp_opt.GraspPlan`, or the older theta + path)."""
    from sim.harness import run_trial

    if "path" in inspect.signature(run_trial).parameters:
        return run_trial(scene, grasp.theta, path=grasp.path, mode=mode, strip_path=strip_path)
    return run_trial(scene, grasp.plan(), mode=mode, strip_path=strip_path)


def _scene_base(robot, cls: str, seed: int, source: str):
    """The scene and what every row of it records (class, seed, size, mass, friction, the limits)."""
    from sim.ideal_grasps import object_limits
    from sim.sampled_grasps import least_part_width
    from sim.scene import make_scene

    scene = make_scene("single", robot, seed=seed, object_class=cls)
    spec = scene.objects[scene.target].spec
    lim = object_limits(scene)
    part_width = least_part_width(scene)
    base = {
        "source": source,
        "class": cls,
        "seed": seed,
        "size": spec.size_class,
        "mass": spec.mass,
        "friction": spec.friction,
        "min_width": lim.min_width,
        "min_part_width": part_width,
        "max_opening": lim.max_opening,
        "weight": lim.weight,
        "friction_grip": lim.friction_grip,
        "too_wide": lim.too_wide,
        "no_part_fits": part_width > lim.max_opening,
        "too_heavy": lim.too_heavy,
    }
    return scene, base


def _outcome_fields(out) -> dict:
    """The row fields of one harness trial."""
    return dict(
        success=bool(out.success),
        robust_success=bool(getattr(out, "robust_success", False)),
        strict_success=bool(out.strict_success),
        failure_reason=out.failure_reason,
        lift_height=out.lift_height,
        slip_translation=out.slip_translation,
        slip_rotation_deg=out.slip_rotation_deg,
        n_contacts=len(out.contacts),
        contact_force_n=float(sum(c.normal_force for c in out.contacts)),  # at the end of closing
        hand_position_error=getattr(out, "hand_position_error", float("nan")),
        approach_fraction=getattr(out, "approach_fraction", float("nan")),
        guard_stopped=getattr(out, "guard_stopped", None),
        object_displacement_before_close=getattr(out, "object_displacement_before_close", float("nan")),
        detail=out.detail,
    )


def sampled_scene_rows(robot, cls: str, seed: int, modes, candidates: int, sample_seed: int = 0) -> list[dict]:
    """Every mode's row of one scene with the sampled source (:func:`sim.sampled_grasps.best_of_n`): the
    floating row is the best of the ``candidates`` floating trials, the arm row the arm grasp's trial."""
    from sim.sampled_grasps import best_of_n

    t0 = time.perf_counter()
    scene, base = _scene_base(robot, cls, seed, "sampled")
    res = best_of_n(scene, n=candidates, seed=sample_seed, arm="arm" in modes)
    s = res.sampled
    base.update(
        candidates=candidates,
        sample_seed=sample_seed,
        sampled=len(s.grasps),
        draws=s.draws,
        rejected=s.rejected,
        sample_s=s.seconds,
        lifted=len(res.lifted),
        robust=int(sum(o.robust_success for o in res.floating)),
        candidate_trials=[
            {"reason": o.failure_reason, "robust": bool(o.robust_success), "s": o.wall_time, **g.as_dict()}
            for g, o in zip(s.grasps, res.floating, strict=True)
        ],
        floating_trial_s=res.floating_s / max(1, len(res.floating)),  # per candidate trial
    )
    rows = []
    for mode in modes:
        row = {**base, "mode": mode}
        if mode == "floating":
            best = next((o for o in res.floating if o.robust_success), None)
            best = best or next((o for o in res.floating if o.success), None)
            if best is not None:
                row.update(_outcome_fields(best))
            else:
                row.update(
                    success=False, robust_success=False, strict_success=False, failure_reason=res.floating_failure()
                )
            row["strict_success"] = any(o.strict_success for o in res.floating)
            row["trial_s"] = res.floating_s
        else:
            if res.arm is not None:
                row.update(_outcome_fields(res.arm))
            else:
                row.update(success=False, robust_success=False, strict_success=False, failure_reason=res.arm_failure())
            row.update(
                arm_grasp=res.arm_grasp,
                arm_tried=res.arm_tried,
                trial_s=res.arm_s,
                reaimed_deg=None if res.arm_used is None else res.arm_used.params.get("reaimed_deg"),
                grasp=None if res.arm_used is None else res.arm_used.as_dict(),
            )
        row["scene_s"] = time.perf_counter() - t0
        rows.append(row)
    for row in rows[1:]:  # the candidates' list once per scene
        row["candidate_trials"] = "see the floating row" if "floating" in modes else row["candidate_trials"]
    return rows


def scene_rows(robot, cls: str, seed: int, modes, strips: Path | None) -> list[dict]:
    """Every mode's trial row of one scene (one pose of one class) with the rule's grasp (``--source rule``)."""
    from sim.errors import SimError
    from sim.ideal_grasps import ideal_grasp

    t0 = time.perf_counter()
    scene, base = _scene_base(robot, cls, seed, "rule")
    try:
        grasp = ideal_grasp(scene)
        grasp_err = None
    except SimError as exc:
        grasp, grasp_err = None, str(exc)
    grasp_s = time.perf_counter() - t0
    rows = []
    for mode in modes:
        t = time.perf_counter()
        row = {**base, "mode": mode, "grasp_s": grasp_s}
        if grasp is None:
            row.update(
                success=False,
                robust_success=False,
                strict_success=False,
                failure_reason="no_ideal_grasp",
                detail=grasp_err,
            )
        else:
            strip = strips / f"{robot.name}_{cls}_{seed}_{mode}.png" if strips else None
            out = execute(scene, grasp, mode, strip)
            row.update(**_outcome_fields(out), grasp={k: v for k, v in grasp.as_dict().items() if k not in ("theta",)})
        row["trial_s"] = time.perf_counter() - t
        rows.append(row)
    return rows


def _rate(rows: list[dict], key: str = "success") -> float:
    return float(np.mean([bool(r.get(key, False)) for r in rows])) if rows else float("nan")


def _mode_entry(m: list[dict]) -> dict:
    reasons: dict[str, int] = {}
    for r in m:
        if not r["success"]:
            reasons[str(r["failure_reason"])] = reasons.get(str(r["failure_reason"]), 0) + 1
    return {
        "trials": len(m),
        "successes": int(sum(r["success"] for r in m)),
        "robust_successes": int(sum(bool(r.get("robust_success", False)) for r in m)),
        "success_rate": _rate(m),
        "robust_success_rate": _rate(m, "robust_success"),
        "strict_success_rate": _rate(m, "strict_success"),
        "failure_reasons": reasons,
    }


def aggregate(rows: list[dict], classes: list[str], modes, source: str = "rule") -> dict:
    """Per class and mode the successes, robust successes and failure reasons, the limits, the exclusions (see
    the module docstring: by part for ``sampled``, by the whole object for ``rule``) and the overall rates
    over the graspable classes."""
    per_class, excluded = {}, {}
    for cls in classes:
        rs = [r for r in rows if r["class"] == cls]
        if not rs:
            continue
        scenes = list({r["seed"]: r for r in rs}.values())
        n = len(scenes)
        wide = sum(r["too_wide"] for r in scenes)
        unfit = sum(bool(r.get("no_part_fits", r["too_wide"])) for r in scenes)
        heavy = sum(r["too_heavy"] for r in scenes)
        part_w = [r.get("min_part_width", float("nan")) for r in scenes]
        entry = {
            "scenes": n,
            "min_width_m": [float(min(r["min_width"] for r in scenes)), float(max(r["min_width"] for r in scenes))],
            "min_part_width_m": [float(np.nanmin(part_w)), float(np.nanmax(part_w))]
            if not np.isnan(part_w).all()
            else [float("nan"), float("nan")],
            "max_opening_m": float(scenes[0]["max_opening"]),
            "weight_n": [float(min(r["weight"] for r in scenes)), float(max(r["weight"] for r in scenes))],
            "friction_grip_n": [
                float(min(r["friction_grip"] for r in scenes)),
                float(max(r["friction_grip"] for r in scenes)),
            ],
            "too_wide": wide,
            "no_part_fits": unfit,
            "too_heavy": heavy,
        }
        if source == "sampled":
            entry["candidates_lifted"] = int(sum(r.get("lifted", 0) for r in scenes))
            entry["candidates_run"] = int(sum(r.get("sampled", 0) for r in scenes))
        for mode in modes:
            entry[mode] = _mode_entry([r for r in rs if r["mode"] == mode])
        per_class[cls] = entry
        # excluded: a class the best-case grasps do not lift (floating hand, below the target) where most poses
        # are physically out of the hand's reach by a measure (a class the hand does lift is never excluded)
        lifted = entry.get("floating", {}).get("success_rate", 0.0)
        opening = entry["max_opening_m"] * 100
        if lifted >= TARGET_SUCCESS:
            pass
        elif source == "sampled" and 2 * unfit > n:
            w = entry["min_part_width_m"]
            excluded[cls] = (
                f"no part fits: every part's least width {w[0] * 100:.1f}-{w[1] * 100:.1f} cm (the narrowest part) > "
                f"the hand's opening {opening:.1f} cm in {unfit}/{n} poses"
            )
        elif source != "sampled" and 2 * wide > n:
            excluded[cls] = (
                f"too wide: least width {entry['min_width_m'][0] * 100:.1f}-{entry['min_width_m'][1] * 100:.1f} cm "
                f"> the hand's opening {opening:.1f} cm in {wide}/{n} poses"
            )
        elif 2 * heavy > n:
            excluded[cls] = (
                f"too heavy: weight {entry['weight_n'][0]:.1f}-{entry['weight_n'][1]:.1f} N > friction x grip "
                f"{entry['friction_grip_n'][0]:.1f}-{entry['friction_grip_n'][1]:.1f} N in {heavy}/{n} poses"
            )
    graspable = [c for c in per_class if c not in excluded]
    overall = {}
    for mode in modes:
        m = [r for r in rows if r["mode"] == mode and r["class"] in graspable]
        overall[mode] = {"trials": len(m), "success_rate": _rate(m), "robust_success_rate": _rate(m, "robust_success"),
                         "strict_success_rate": _rate(m, "strict_success")}  # fmt: skip
    met = {
        "excluded_at_most_2": len(excluded) <= MAX_EXCLUDED,
        **{f"{mode}_at_least_90": bool(overall[mode]["success_rate"] >= TARGET_SUCCESS) for mode in modes},
    }
    return {
        "per_class": per_class,
        "excluded": excluded,
        "graspable": graspable,
        "overall": overall,
        "targets": {"success": TARGET_SUCCESS, "max_excluded": MAX_EXCLUDED, "met": met},
    }


def rule_beside(rule_rows: list[dict], rows: list[dict], modes, graspable) -> dict:
    """The rule's results on the scenes the sampled run has (same class and seed): per class and mode
    successes/trials, and overall over ``graspable``."""
    scenes = {(r["class"], r["seed"]) for r in rows}
    rr = [r for r in rule_rows if (r["class"], r["seed"]) in scenes and r["mode"] in modes]
    per_class = {}
    for cls in sorted({r["class"] for r in rr}):
        per_class[cls] = {
            mode: _mode_entry([r for r in rr if r["class"] == cls and r["mode"] == mode]) for mode in modes
        }
    overall = {}
    for mode in modes:
        m = [r for r in rr if r["mode"] == mode and r["class"] in graspable]
        overall[mode] = {"trials": len(m), "success_rate": _rate(m), "robust_success_rate": _rate(m, "robust_success")}
    return {"per_class": per_class, "overall": overall, "scenes": len({(r["class"], r["seed"]) for r in rr})}


def _cell(e: dict) -> str:
    return f"{e['successes']}/{e['trials']}"


def table_markdown(payload: dict) -> str:
    """The per-class table (lift and robust success in each mode, the rule's beside a sampled run's, limits,
    exclusions) as Markdown."""
    modes = payload["config"]["modes"]
    rule = payload.get("rule")
    cols = []
    for m in modes:
        cols += [m, f"{m} robust"] + ([f"{m} rule"] if rule else [])
    lines = [
        "| class | " + " | ".join(cols) + " | least width / part (cm) | weight / friction x grip (N) | failures |",
        "|---" * (len(cols) + 4) + "|",
    ]
    for cls, e in payload["per_class"].items():
        cells = []
        for m in modes:
            cells += [_cell(e[m]), f"{e[m]['robust_successes']}/{e[m]['trials']}"]
            if rule:
                r = rule["per_class"].get(cls, {}).get(m)
                cells.append(_cell(r) if r else "-")
        fails = "; ".join(
            f"{m}: " + ", ".join(f"{k} {v}" for k, v in e[m]["failure_reasons"].items())
            for m in modes
            if e[m]["failure_reasons"]
        )
        name = f"{cls} (excluded)" if cls in payload["excluded"] else cls
        w, pw = e["min_width_m"], e.get("min_part_width_m", [float("nan")] * 2)
        lines.append(
            f"| {name} | " + " | ".join(cells) + f" | {w[0] * 100:.1f}-{w[1] * 100:.1f} / {pw[1] * 100:.1f} | "
            f"{e['weight_n'][1]:.1f} / {e['friction_grip_n'][0]:.0f} | {fails} |"
        )
    o = payload["overall"]
    cells = []
    for m in modes:
        cells += [
            f"**{o[m]['success_rate'] * 100:.0f}%** ({o[m]['trials']})",
            f"{o[m]['robust_success_rate'] * 100:.0f}%",
        ]
        if rule:
            ro = rule["overall"][m]
            cells.append(f"{ro['success_rate'] * 100:.0f}% ({ro['trials']})" if ro["trials"] else "-")
    lines.append("| **graspable classes** | " + " | ".join(cells) + " | | | |")
    return "\n".join(lines)


def _read_log(log: Path) -> list[dict]:
    return [json.loads(line) for line in log.read_text().splitlines() if line.strip()] if log.is_file() else []


class HarnessCalibration:
    """The calibration as a runner benchmark (:mod:`benchmarks.runner`): one run per robot, no method (so the
    test-split guard does not apply); a unit is one scene (class, pose seed) with a row per mode, keyed by class,
    seed and mode; ``trials_per_unit`` poses per class; the seed offset must be 0 (the seed rule is fixed). The
    split is ``validation`` for training classes only, else ``test``. Options: ``source`` (``sampled`` or
    ``rule``), ``candidates`` and ``sample_seed`` (sampled), ``classes`` (None: all 18), ``modes``, ``strips``
    (rule: a folder for a PNG strip of every trial), ``rule_out`` (sampled: the rule's results JSON shown
    beside)."""

    name = "harness_calibration"
    key_fields = ("class", "seed", "mode")
    pair_fields = None
    together = False
    guarded = False
    options = {"source": "sampled", "candidates": DEFAULT_CANDIDATES, "sample_seed": 0, "classes": None,
               "modes": MODES, "strips": None, "rule_out": None}  # fmt: skip

    def prepare(self, spec, robot_name: str, methods, out: Path):
        import sim  # noqa: F401  (sets MUJOCO_GL)
        from benchmarks.runner import Prepared, SpecError
        from kinematics import load_robot
        from sim.objects import NOVEL_CLASSES
        from sim.trial_log import TrialLog

        o = {**self.options, **spec.options}
        if methods:
            raise SpecError("the harness calibration runs no method: its spec names methods=()")
        if spec.seed_offset != 0:
            raise SpecError("the calibration's scene seeds are fixed (1000 * (class index + 1) + pose): seed offset 0")
        if o["source"] not in SOURCES:
            raise SpecError(f"option source must be one of {', '.join(SOURCES)}; got {o['source']!r}")
        if o["candidates"] < 1:
            raise SpecError(f"option candidates must be at least 1; got {o['candidates']}")
        known = known_classes()
        classes = list(o["classes"]) if o["classes"] else all_classes()
        unknown = sorted(set(classes) - set(known))
        if unknown:
            raise SpecError(f"unknown classes {unknown}; known: {', '.join(known)}")
        modes = list(o["modes"])
        if not modes or not set(modes) <= set(MODES):
            raise SpecError(f"modes takes {', '.join(MODES)}; got {modes!r}")
        split = "test" if any(c in NOVEL_CLASSES for c in classes) else "validation"
        if spec.split != split:
            raise SpecError(f"these classes are of the {split} split; the spec names {spec.split!r}")
        log = TrialLog(out.with_suffix(".trials.jsonl"), self.key_fields)
        if o["source"] == "sampled":  # a log of other candidates or another seed is not continued
            other = {(r.get("candidates"), r.get("sample_seed")) for r in log.rows}
            other -= {(o["candidates"], o["sample_seed"])}
            if other:
                raise SpecError(
                    f"{log.path} holds rows of other candidates/sample_seed {sorted(other)}: pass another --out"
                )
        strips = Path(o["strips"]) if o["strips"] else None
        if strips:
            strips.mkdir(parents=True, exist_ok=True)
        robot = load_robot(robot_name)
        plan = [(c, 1000 * (known.index(c) + 1) + t) for c in classes for t in range(spec.trials_per_unit)]
        sampled = o["source"] == "sampled"
        config = {"robot": robot_name, "source": o["source"], "candidates": o["candidates"],
                  "sample_seed": o["sample_seed"], "poses": spec.trials_per_unit, "classes": classes, "modes": modes,
                  "strips": o["strips"], "out": str(out), "rule_out": o["rule_out"],
                  "seed_rule": "1000 * (class index + 1) + pose"}  # fmt: skip
        extra = {"source": o["source"], "candidates": o["candidates"] if sampled else None,
                 "sample_seed": o["sample_seed"] if sampled else None}  # fmt: skip
        state = {"plan": plan, "classes": classes, "modes": modes, "strips": strips, "options": o}
        return Prepared(
            robot,
            (),
            f"{robot.name}/calibration/{o['source']}",
            [s for _, s in plan],
            len(plan),
            None,
            "oracle",
            extra,
            config,
            state,
        )

    def units(self, run, log):
        return run.state["plan"]

    def run_unit(self, run, unit, log) -> None:
        cls, seed = unit
        st, o = run.state, run.state["options"]
        todo = [m for m in st["modes"] if not log.done(seed=seed, mode=m, **{"class": cls})]
        if not todo:
            return
        if o["source"] == "sampled":
            new = sampled_scene_rows(run.robot, cls, seed, todo, o["candidates"], o["sample_seed"])
        else:
            new = scene_rows(run.robot, cls, seed, todo, st["strips"])
        for row in new:
            log.append(row)

    def describe(self, run, row: dict, log) -> str:
        text = f"{row['class']} seed {row['seed']} {row['mode']}: {'ok' if row['success'] else row['failure_reason']}"
        if row.get("source") == "sampled" and "lifted" in row:
            text += f" ({row['lifted']}/{row['sampled']} candidates lifted)"
        return text

    def payload(self, run, log, prov: dict) -> dict:
        from sim.ideal_grasps import hand_capacity

        st, o = run.state, run.state["options"]
        classes, modes = st["classes"], st["modes"]
        wanted = set(st["plan"])
        rows = [dict(r) for r in log.rows if (r["class"], r["seed"]) in wanted and r["mode"] in modes]
        cap = hand_capacity(run.robot)

        def refresh(rs):  # the limits against the hand as it is now (a log may span a change of the hand's figures)
            for r in rs:
                r["max_opening"], r["friction_grip"] = cap.max_opening, r["friction"] * cap.total_grip_force
                r["too_wide"], r["too_heavy"] = r["min_width"] > cap.max_opening, r["weight"] > r["friction_grip"]
                if "min_part_width" in r:
                    r["no_part_fits"] = r["min_part_width"] > cap.max_opening

        refresh(rows)
        seeds = sorted({r["seed"] for r in rows})
        prov["seeds"] = seeds
        payload = {
            "benchmark": "harness_calibration",
            "source": o["source"],
            "config": run.config,
            "provenance": prov,
            "hand": {
                "max_opening_m": cap.max_opening,
                "fingertip_radius_m": cap.fingertip_radius,
                "grip_force_per_dof_n": cap.grip_force_per_dof,
                "total_grip_force_n": cap.total_grip_force,
            },
            **aggregate(rows, classes, modes, o["source"]),
            "seeds": seeds,
        }
        if o["source"] == "sampled":
            per_trial = [r["floating_trial_s"] for r in rows if r["mode"] == "floating" and "floating_trial_s" in r]
            payload["timing"] = {
                "floating_trial_s_median": float(np.median(per_trial)) if per_trial else float("nan"),
                "scene_s_median": float(np.median([r["scene_s"] for r in rows])) if rows else float("nan"),
            }
            rule_default = Path(f"results/harness_calibration_{run.config['robot']}.json")
            rule_log = Path(o["rule_out"] or rule_default).with_suffix(".trials.jsonl")
            rule_rows = [r for r in _read_log(rule_log) if r.get("source", "rule") == "rule"]
            if rule_rows:
                refresh(rule_rows)
                payload["rule"] = {"log": str(rule_log), **rule_beside(rule_rows, rows, modes, payload["graspable"])}
                if not payload["rule"]["scenes"]:
                    del payload["rule"]
        payload["trials"] = rows
        payload["table_markdown"] = table_markdown(payload)
        return payload

    def finish(self, payload: dict, out: Path) -> dict:
        print(payload["table_markdown"])
        return {k: payload[k] for k in ("overall", "excluded", "targets")}


BENCHMARK = HarnessCalibration()


def main(argv: list[str] | None = None) -> int:
    """The calibration's command line: its arguments made into a :class:`benchmarks.runner.Spec` and run
    (``--report-only``: no unit run, the log aggregated)."""
    from benchmarks.runner import Judge, Spec, SpecError, run_spec
    from benchmarks.splits import SplitProtocolError
    from sim.objects import NOVEL_CLASSES

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument(
        "--source",
        choices=SOURCES,
        default="sampled",
        help="best-case grasps: sampled around the true object, best of --candidates (default), or the "
        "section rule of sim.ideal_grasps",
    )
    p.add_argument(
        "--candidates",
        type=int,
        default=DEFAULT_CANDIDATES,
        help=f"sampled: candidates per scene, each a floating trial (default {DEFAULT_CANDIDATES})",
    )
    p.add_argument("--sample-seed", type=int, default=0, help="sampled: the candidates' seed (default 0)")
    p.add_argument("--poses", type=int, default=6, help="random poses per class (default 6)")
    p.add_argument("--classes", default=None, help="comma-separated classes (default: all 18)")
    p.add_argument("--modes", default=",".join(MODES))
    p.add_argument("--strips", default=None, help="rule: folder for a PNG strip of every trial")
    p.add_argument(
        "--out", default=None, help="results JSON (default results/harness_calibration_[sampled_]<robot>.json)"
    )
    p.add_argument(
        "--rule-out",
        default=None,
        help="sampled: the rule's results JSON whose trial log is shown beside (default "
        "results/harness_calibration_<robot>.json)",
    )
    p.add_argument("--report-only", action="store_true", help="aggregate the trial log without running trials")
    args = p.parse_args(argv)
    if args.candidates < 1:
        p.error(f"--candidates must be at least 1; got {args.candidates}")
    prefix = "harness_calibration_" if args.source == "rule" else "harness_calibration_sampled_"
    out = args.out or f"results/{prefix}{{robot}}.json"
    classes = tuple(args.classes.split(",")) if args.classes else None
    known = set(known_classes())
    if classes and not set(classes) <= known:
        p.error(f"unknown classes {sorted(set(classes) - known)}; known: {', '.join(known_classes())}")
    options = {"source": args.source, "candidates": args.candidates, "sample_seed": args.sample_seed,
               "classes": classes, "modes": tuple(m for m in args.modes.split(",") if m), "strips": args.strips,
               "rule_out": args.rule_out}  # fmt: skip
    try:
        split = "test" if any(c in NOVEL_CLASSES for c in classes or all_classes()) else "validation"
        spec = Spec(
            "harness_calibration",
            "harness_calibration",
            split,
            (args.robot,),
            (),
            args.poses,
            0,
            Judge("oracle"),
            out,
            options=options,
        )
        run_spec(spec, limit=0 if args.report_only else None)
    except (SpecError, SplitProtocolError) as e:
        p.error(str(e))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
