"""The judge's contact settings: fingers sinking into objects under MuJoCo's default soft contacts against the
stiff ones of :class:`sim.physics.PhysicsConfig`, on the validation split.

    python -m benchmarks.judge_contacts --robot wam_barrett --per-class 10 --meshes 8

Per scene (held-out training-class scenes, and the first ``--meshes`` validation meshes at one pose each), the
``geometric`` method plans once on the scene built with each contact setting and the arm-mode harness executes
it. Reported per setting: lift and robust successes (Wilson 95%), the median over successful trials of the
hold's median hand-object penetration (``TrialOutcome.hold_penetration``), its maximum, and the trials that
diverged (``sim_unstable``). The settings are in the JSON (``settings``). Rows go to ``<out>.trials.jsonl`` as
they finish; a rerun resumes.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks._common import environment, provenance, write_json

#: MuJoCo's default contact reference and impedance, the judge's before JUDGE_VERSION 2.
SOFT = {"contact_solref": (0.02, 1.0), "contact_solimp": (0.9, 0.95, 0.001, 0.5, 2.0)}


def settings() -> dict[str, dict]:
    from sim.physics import PhysicsConfig

    stiff = PhysicsConfig()
    return {
        "soft (MuJoCo default)": SOFT,
        "stiff (judge)": {"contact_solref": stiff.contact_solref, "contact_solimp": stiff.contact_solimp},
    }


def summarise(rows: list[dict]) -> dict:
    from sim.trial_log import wilson

    held = [r for r in rows if r["success"] and r["hold_penetration"] is not None]
    pen = [r["hold_penetration"] for r in held]
    lifts, robust = sum(r["success"] for r in rows), sum(r["robust_success"] for r in rows)
    return {
        "trials": len(rows),
        "lifts": lifts,
        "lift_ci": list(wilson(lifts, len(rows))),
        "robust": robust,
        "robust_ci": list(wilson(robust, len(rows))),
        "penetration_median_m": float(np.median(pen)) if pen else None,
        "penetration_max_m": float(np.max(pen)) if pen else None,
        "sim_unstable": sum(r["failure_reason"] == "sim_unstable" for r in rows),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="wam_barrett")
    p.add_argument("--per-class", type=int, default=10, help="held-out scenes per training class (default %(default)s)")
    p.add_argument("--meshes", type=int, default=8, help="validation meshes, one pose each (default %(default)s)")
    p.add_argument("--out", default=None, help="default results/judge_contacts_<robot>.json")
    args = p.parse_args(argv)
    if args.per_class < 0 or args.meshes < 0:
        p.error("--per-class and --meshes must be >= 0")
    out = Path(args.out or f"results/judge_contacts_{args.robot}.json")
    from benchmarks.splits import VALIDATION_MESHES, validation_dir, validation_scene_seeds
    from sim.episode import Episode
    from sim.mesh_objects import load_mesh_object
    from sim.objects import TRAINING_CLASSES
    from sim.physics import PhysicsConfig
    from sim.trial_log import TrialLog

    scenes = [(c, None, s) for c in TRAINING_CLASSES for s in validation_scene_seeds(c, args.per_class)]
    for i, vm in enumerate(VALIDATION_MESHES[: args.meshes]):
        scenes.append((None, vm, validation_scene_seeds(TRAINING_CLASSES[0], 1, offset=500 + i)[0]))
    log = TrialLog(out.with_suffix(".trials.jsonl"), ("seed", "object", "setting"))
    t0 = time.time()
    for k, (cls, vm, seed) in enumerate(scenes):
        mesh = load_mesh_object(validation_dir() / vm.file, mass=vm.mass_kg) if vm is not None else None
        name = cls if vm is None else vm.name
        for label, contact in settings().items():
            if log.done(seed=seed, object=name, setting=label):
                continue
            ep = Episode.start(
                args.robot, "single", seed=seed, object_class=cls, mesh_object=mesh, physics=PhysicsConfig(**contact)
            )
            ep.plan(method="geometric")
            out_ = ep.execute(mode="arm") if ep.result.ok else None
            row = {"seed": seed, "object": name, "setting": label, "success": bool(out_ and out_.success),
                   "robust_success": bool(out_ and out_.robust_success),
                   "hold_penetration": None if out_ is None or not np.isfinite(out_.hold_penetration)
                   else float(out_.hold_penetration),
                   "failure_reason": "no_grasp" if out_ is None else out_.failure_reason}  # fmt: skip
            log.append(row)
        print(f"[judge_contacts] {k + 1}/{len(scenes)} {name}: {time.time() - t0:.0f} s", file=sys.stderr, flush=True)
    per = {label: summarise(log.select(setting=label)) for label in settings()}
    payload = {
        "benchmark": "judge_contacts",
        "config": vars(args),
        "settings": {k: {n: list(v) for n, v in s.items()} for k, s in settings().items()},
        "results": per,
        "provenance": provenance("validation", 0, sorted({s for _, _, s in scenes}), args.robot, target="oracle"),
        **environment(),
    }
    write_json(payload, out)
    print(json.dumps(per, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
