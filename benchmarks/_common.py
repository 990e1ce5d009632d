"""What every benchmark records beside its numbers: machine, versions, config, provenance (commit, split, seeds,
model hashes, judge version, target source); the JSON writer."""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

PACKAGES = ("grasp-opt", "numpy", "numba", "scipy", "pin", "coal", "casadi", "mujoco", "scikit-learn")


def environment() -> dict:
    versions = {}
    for p in PACKAGES:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = None
    return {
        "machine": {
            "platform": platform.platform(),
            "processor": platform.machine(),
            "cpu_count": os.cpu_count(),
            "python": platform.python_version(),
        },
        "versions": versions,
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }


def git_state(root: str | Path | None = None) -> dict:
    """``commit`` (HEAD's hash, None outside a git checkout) and ``dirty`` (tracked files changed, or untracked files,
    other than the results, ``results/``, and the prose, ``docs/`` and ``*.md``, which no run reads) of the repository
    at ``root`` (default: this package's)."""
    root = Path(root) if root is not None else Path(__file__).resolve().parent.parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True)
        status = subprocess.run(["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}
    changed = [ln for ln in status.stdout.splitlines() if ln and not _prose_or_result(ln[3:].strip('"'))]
    return {"commit": commit.stdout.strip(), "dirty": bool(changed)}


def _prose_or_result(path: str) -> bool:
    """Whether a changed file is one no run reads: a result, or the documentation."""
    path = path.split(" -> ")[-1]
    return path.startswith(("results/", "docs/")) or path.endswith(".md")


_STARTED: dict | None = None


def started_state() -> dict:
    """:func:`git_state` of this package's repository when this process first asked (``benchmarks._common`` asks at
    import, as a benchmark starts): the commit a run's results were computed at, whatever is committed while it
    runs."""
    global _STARTED
    if _STARTED is None:
        _STARTED = git_state()
    return _STARTED


def run_state() -> dict:
    """A result's ``commit`` (the one its process started at, :func:`started_state`) and ``dirty`` (the code differed
    from it at the start or differs now), with ``commit_at_write`` where HEAD moved during the run."""
    start, now = started_state(), git_state()
    dirty = None if start["dirty"] is None else bool(start["dirty"] or now["dirty"])
    state = {"commit": start["commit"], "dirty": dirty}
    if now["commit"] != start["commit"]:
        state["commit_at_write"] = now["commit"]
    return state


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def model_hashes(robot_name: str, model: str | Path | None) -> dict[str, str | None]:
    """The sha256 of the model file a benchmark's planner scores with: ``model`` (a path, or ``"heuristic"``), or the
    robot's shipped one (None when there is none: the planner then uses the heuristic score)."""
    if model == "heuristic":
        return {"heuristic": None}
    if model is not None:
        return {str(model): file_sha256(model)}
    from grasp_opt.score.model import default_model_path

    path = default_model_path(robot_name)
    return {path.name: file_sha256(path) if path.is_file() else None}


def provenance(split: str, seed_offset: int, seeds, robot: str, model=None, target: str = "segmented", **extra) -> dict:
    """What a result needs to be trusted and reproduced: the commit the run started at and whether its code was dirty
    then or since (:func:`run_state`; ``commit_at_write`` too where HEAD moved before the result was written), the split
    (:mod:`benchmarks.splits`), the seed offset and the seeds, the model files' hashes, the judge's version and
    how the target was found (``"segmented"``: the planner's segmenter; ``"oracle"``: the ground-truth mask)."""
    from benchmarks.splits import SPLITS
    from sim.trial import JUDGE_VERSION

    if split not in (*SPLITS, "user"):
        raise ValueError(f"split must be one of {', '.join(SPLITS)} or 'user' (a user's mesh); got {split!r}")
    return {
        **run_state(),
        "split": split,
        "seed_offset": int(seed_offset),
        "seeds": [int(s) for s in seeds],
        "models": model_hashes(robot, model),
        "judge_version": JUDGE_VERSION,
        "target": target,
        **extra,
    }


def add_validation_scene_arguments(parser) -> None:
    """``--trials-per-class``, ``--seed`` (the offset) and ``--meshes``: the Table 1 validation scenes a benchmark reads
    (:func:`benchmarks.table1.trial_plan`); :func:`validation_trials` turns the parsed arguments into them."""
    parser.add_argument(
        "--trials-per-class", type=int, default=6, help="scenes per class and mesh (default %(default)s)"
    )
    parser.add_argument("--seed", type=int, default=0, help="validation seed offset, as benchmarks.table1's --seed")
    parser.add_argument(
        "--meshes", action=argparse.BooleanOptionalAction, default=True, help="the validation meshes too"
    )


def validation_trials(parser, args) -> list[tuple]:
    """The ``(class or None, mesh file or None, seed)`` trials of :func:`add_validation_scene_arguments`' arguments
    (``parser.error`` for fewer than one per class)."""
    if args.trials_per_class < 1:
        parser.error("--trials-per-class must be at least 1")
    import sim  # noqa: F401  (registers the simulated objects)
    from benchmarks.table1 import trial_plan

    return trial_plan("validation", args.trials_per_class, args.seed, meshes=args.meshes)[0]


def run_validation_scenes(trials: list[tuple], log, row_of, describe, tag: str) -> list[dict]:
    """Each of ``trials`` (:func:`validation_trials`) not yet in ``log`` (a :class:`sim.trial_log.TrialLog` keyed by
    class and seed): ``row_of(cls, mesh, seed)`` (the mesh loaded) appended to the log as it finishes, with a progress
    line ``[tag] k/n name seed S: describe(row)`` on stderr. Returns the log's rows of those trials (a rerun
    continues where the last stopped)."""
    for k, (cls, mesh_file, seed) in enumerate(trials):
        name = cls or mesh_file.object_class
        if log.done(**{"class": name, "seed": seed}):
            continue
        row = row_of(cls, None if mesh_file is None else mesh_file.load(), seed)
        log.append(row)
        print(f"[{tag}] {k + 1}/{len(trials)} {name} seed {seed}: {describe(row)}", file=sys.stderr)
    wanted = {(cls or m.object_class, s) for cls, m, s in trials}
    return [r for r in log.rows if (r["class"], r["seed"]) in wanted]


def add_judge_arguments(parser, grip_force: bool = True) -> None:
    """``--target`` (the planner's segmenter or the ground-truth mask) and, with ``grip_force``, ``--grip-force``
    (the hand's stall force in the judge), as every table takes them."""
    parser.add_argument(
        "--target",
        choices=("segmented", "oracle"),
        default="segmented",
        help="the planner's segmenter or the ground-truth mask (default %(default)s)",
    )
    if grip_force:
        parser.add_argument(
            "--grip-force", type=float, default=None, help="the hand's stall force in N (default: hand.json)"
        )


def hold_option(value):
    """A benchmark's option ``hold`` (how the judge's fingers hold after closing): ``value`` as
    :class:`sim.trial.TrialConfig` checks it, or a :class:`benchmarks.runner.SpecError` naming the option."""
    from benchmarks.runner import SpecError
    from sim.errors import SimError
    from sim.trial import TrialConfig

    try:
        TrialConfig(hold=value).validate()
    except SimError as e:
        raise SpecError(f"option hold: {e}") from None
    return value


def check_judge_arguments(parser, args) -> None:
    """A ``--grip-force`` that is not a positive force is a ``parser`` error."""
    grip = getattr(args, "grip_force", None)
    if grip is not None and not grip > 0:
        parser.error("--grip-force must be a positive force in N")


def guard_test_run(parser, prov: dict, out, benchmark: str) -> None:
    """:func:`benchmarks.splits.check_test_run`, its refusal a ``parser`` error (one line, exit 2)."""
    from benchmarks.splits import SplitProtocolError, check_test_run

    try:
        check_test_run(prov, out, benchmark)
    except SplitProtocolError as e:
        parser.error(str(e))


def novel_classes(parser, arg: str | None) -> list[str]:
    """The novel classes a ``--classes`` argument names (comma-separated; every one when None); a name that is
    not a novel class is a ``parser`` error listing the known ones."""
    from sim.objects import NOVEL_CLASSES

    classes = list(NOVEL_CLASSES) if arg is None else arg.split(",")
    unknown = sorted(set(classes) - set(NOVEL_CLASSES))
    if unknown:
        parser.error(f"--classes: not novel classes: {', '.join(unknown)}; known: {', '.join(NOVEL_CLASSES)}")
    return classes


def write_json(payload: dict, out: str | Path) -> Path:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, default=float) + "\n")
    tmp.replace(out)
    return out


def median_us(fn, repeats: int) -> float:
    """Median wall time of ``fn()`` in microseconds over ``repeats`` calls (after one warm-up call)."""
    import numpy as np

    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times) * 1e6)


def save_figure(fig, out: str | Path) -> Path:
    """Lay out ``fig``, write it as a PNG (100 dpi) to ``out`` and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return Path(out)


started_state()  # a run's commit is the one it started at
