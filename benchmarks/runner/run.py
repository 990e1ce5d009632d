"""The one loop every spec runs through: for each robot (and method, where the benchmark runs methods apart)
prepare the run, refuse a test run the protocol forbids, skip the units the trial log already holds, run the
others (progress on stderr, each row appended to ``<out>.trials.jsonl`` as it ends), write the JSON with its
provenance, then compute the spec's pre-registered comparison into the JSON of both arms.

A benchmark (the ``BENCHMARK`` object of ``benchmarks/<name>.py``) is anything with the attributes and methods of
:class:`Benchmark`; the runner owns everything else. No decision depends on wall time: ``limit`` counts units.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import sys
import time
from collections.abc import Iterable, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Protocol

from benchmarks.runner.compare import compare
from benchmarks.runner.spec import Spec, SpecError

__all__ = ["Benchmark", "Prepared", "RunResult", "benchmark_of", "load_spec", "run_spec"]


@dataclass
class Prepared:
    """One run of a spec as its benchmark set it up: the loaded ``robot`` (:class:`kinematics.Robot`), its
    ``methods``, ``run_id`` (the configuration, as the test-split guard keys it), the scene ``seeds`` (a
    benchmark that picks scenes while running extends them), ``total`` units (None where not known ahead),
    the ``model`` argument and ``target`` (for the provenance), ``extra`` provenance fields, ``config`` (what the
    JSON records as its configuration) and ``state`` (the benchmark's own)."""

    robot: Any
    methods: tuple[str, ...]
    run_id: str
    seeds: list[int]
    total: int | None
    model: str | None = None
    target: str = "segmented"
    extra: dict = field(default_factory=dict)
    config: dict = field(default_factory=dict)
    state: Any = None


class Benchmark(Protocol):
    """What the runner needs of a benchmark.

    ``name`` (the result's ``benchmark``), ``key_fields`` (the trial log's key), ``pair_fields`` (the fields that
    name a unit across methods, for a comparison; None: the benchmark has no paired comparison), ``together``
    (True: a robot's methods run on the same scenes into one result), ``options`` (the spec options it takes,
    name to default), ``guarded`` (False: the benchmark runs no method, so a test-split run of it is not a test
    run of a method and :func:`benchmarks.splits.check_test_run` does not apply)."""

    name: str
    guarded: bool
    key_fields: tuple[str, ...]
    pair_fields: tuple[str, ...] | None
    together: bool
    options: dict

    def prepare(self, spec: Spec, robot: str, methods: tuple[str, ...], out: Path) -> Prepared: ...

    def units(self, run: Prepared, log) -> Iterable[Any]:
        """The units in order; a unit whose rows are in ``log`` is skipped by :meth:`run_unit`."""

    def run_unit(self, run: Prepared, unit, log) -> None:
        """Run what of ``unit`` the log lacks, appending each row to ``log`` as it ends."""

    def describe(self, run: Prepared, row: dict, log) -> str:
        """One progress line for a new row."""

    def payload(self, run: Prepared, log, provenance: dict) -> dict:
        """The result JSON (without the machine and versions) from the log."""

    def finish(self, payload: dict, out: Path) -> dict:
        """Write what else the result has (a chart) and return the summary printed on stdout."""


@dataclass(frozen=True)
class RunResult:
    """One written result: its ``out`` path, robot and methods, the units run now (``new_units``) and whether
    every unit of the run is done (``complete``; False when ``limit`` stopped it)."""

    out: Path
    robot: str
    methods: tuple[str, ...]
    new_units: int
    complete: bool


_END = object()


def benchmark_of(spec: Spec) -> Benchmark:
    """The ``BENCHMARK`` of ``benchmarks/<spec.benchmark>.py``."""
    try:
        module = importlib.import_module(f"benchmarks.{spec.benchmark}")
        return module.BENCHMARK
    except (ImportError, AttributeError):
        msg = f"no benchmark {spec.benchmark!r}: benchmarks/{spec.benchmark}.py defines no BENCHMARK"
        raise SpecError(msg) from None


def load_spec(name: str) -> tuple[Spec, Path]:
    """The ``SPEC`` of a spec file: a path to a ``.py`` file, or a name under ``benchmarks/specs/``."""
    path = Path(name)
    if path.suffix != ".py":
        path = Path(__file__).resolve().parent.parent / "specs" / f"{name}.py"
    if not path.is_file():
        known = sorted(p.stem for p in (Path(__file__).resolve().parent.parent / "specs").glob("[!_]*.py"))
        raise SpecError(f"no spec {name!r} (a .py file, or one of: {', '.join(known)})")
    module_spec = importlib.util.spec_from_file_location(f"_spec_{path.stem}", path)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    spec = getattr(module, "SPEC", None)
    if not isinstance(spec, Spec):
        raise SpecError(f"{path} defines no SPEC (a benchmarks.runner.Spec)")
    return spec, path


def output_path(spec: Spec, robot: str, methods: Sequence[str], template: str | None = None) -> Path:
    """The result JSON of one run: ``template`` (default the spec's ``out``) with its fields filled."""
    return Path(
        (template or spec.out).format(
            name=spec.name, benchmark=spec.benchmark, robot=Path(robot).name, method="-".join(methods)
        )
    )


def _runs(spec: Spec, bench: Benchmark) -> list[tuple[str, tuple[str, ...]]]:
    if bench.together or not spec.methods:
        return [(r, tuple(spec.methods)) for r in spec.robots]
    return [(r, (m,)) for r in spec.robots for m in spec.methods]


def run_spec(
    spec: Spec,
    *,
    out: str | None = None,
    seed_offset: int | None = None,
    limit: int | None = None,
    robots: Sequence[str] | None = None,
    methods: Sequence[str] | None = None,
    spec_file: Path | None = None,
    stream=None,
) -> list[RunResult]:
    """Run ``spec`` (every run, or those of ``robots`` / ``methods``), at most ``limit`` new units per run (the
    arms of a comparison then run the same first units).
    ``out`` replaces the spec's output template and ``seed_offset`` its seed offset. Raises
    :class:`~benchmarks.runner.spec.SpecError` for a spec that cannot run and
    :class:`benchmarks.splits.SplitProtocolError` for a test run the protocol refuses (before any trial). An output is
    written by one run at a time (``<out>.lock``, :mod:`sim.run_lock`): a second run of it is refused while the first
    lives."""
    from benchmarks._common import environment, file_sha256, provenance
    from benchmarks.splits import check_log_commits, check_test_run, other_commits, trial_commits
    from sim.run_lock import RunLockError, hold_run_lock
    from sim.trial_log import TrialLog

    stream = stream or sys.stderr
    if seed_offset is not None:
        spec = replace(spec, seed_offset=seed_offset)
    if limit is not None and limit < 0:
        raise SpecError(f"limit must be >= 0; got {limit}")
    bench = benchmark_of(spec)
    unknown = set(spec.options) - set(bench.options)
    if unknown:
        raise SpecError(f"{spec.benchmark} takes no options {sorted(unknown)}; it takes: {', '.join(bench.options)}")
    runs = _runs(spec, bench)
    for want, have, what in ((robots, spec.robots, "robots"), (methods, spec.methods, "methods")):
        if want and not set(want) <= set(have):
            raise SpecError(f"{sorted(set(want) - set(have))} are not among the spec's {what} {list(have)}")
    runs = [(r, ms) for r, ms in runs if (not robots or r in robots) and (not methods or set(ms) & set(methods))]
    paths = [output_path(spec, robot, ms, out) for robot, ms in runs]
    if len(set(paths)) < len(paths):
        raise SpecError(f"output {out or spec.out}: {len(runs)} runs would share a file; name {{robot}} and {{method}}")
    spec_hash = file_sha256(spec_file) if spec_file is not None else None
    prepared = []  # all refusals before the first trial
    for (robot, ms), path in zip(runs, paths, strict=True):
        run = bench.prepare(spec, robot, ms, path)
        prov = provenance(
            spec.split,
            spec.seed_offset,
            run.seeds,
            run.robot.name,
            run.model,
            run.target,
            **run.extra,
            run=run.run_id,
            spec=spec.name,
            spec_sha256=spec_hash,
        )
        if bench.guarded:
            check_test_run(prov, path, bench.name)
        prepared.append((path, run, prov))
    with ExitStack() as held:  # one run at a time per output: two would run and log the same trials twice
        for path, _, _ in prepared:
            busy = f"{path} is being run (a second run of it now would run and log the same trials twice)"
            try:
                held.enter_context(hold_run_lock(path.with_suffix(".lock"), busy))
            except RunLockError as e:
                raise SpecError(str(e)) from None
        logs = []  # a test log of another commit is refused before any run's first trial
        for path, _, prov in prepared:
            log = TrialLog(path.with_suffix(".trials.jsonl"), bench.key_fields, stamp={"commit": prov["commit"]})
            if bench.guarded:
                check_log_commits(prov, log.rows, path)
            logs.append(log)
        results = []
        for (path, run, prov), log in zip(prepared, logs, strict=True):
            earlier = other_commits(log.rows, prov["commit"])
            if earlier:
                print(
                    f"[{bench.name}] {path}: continuing a log with trials run at commit "
                    f"{', '.join(c[:8] for c in earlier)}; this run is at {str(prov['commit'])[:8]} (the result "
                    "counts each commit's trials: provenance.trial_commits)",
                    file=stream,
                    flush=True,
                )
            new, complete, t0 = 0, True, time.time()
            units = iter(bench.units(run, log))
            while True:
                if limit is not None and new >= limit:  # before drawing the next unit (a draw may pick a scene)
                    complete = False
                    break
                unit = next(units, _END)
                if unit is _END:
                    break
                before = len(log.rows)
                bench.run_unit(run, unit, log)
                new += len(log.rows) > before
                for row in log.rows[before:]:
                    count = f"{len(log.rows)}" + (f"/{run.total}" if run.total is not None else "")
                    print(
                        f"[{bench.name}] {count} {bench.describe(run, row, log)}; {time.time() - t0:.0f} s",
                        file=stream,
                        flush=True,
                    )
            prov["seeds"] = [int(s) for s in run.seeds]
            prov["trial_commits"] = trial_commits(log.rows)
            payload = bench.payload(run, log, prov)
            payload.update(spec=spec.as_dict(), complete=complete, **environment())
            _write(payload, path)
            print(json.dumps(bench.finish(payload, path), indent=2, default=float))
            results.append(RunResult(path, run.robot.name, run.methods, new, complete))
    if spec.comparison is not None:
        _compare(spec, bench, results, out)
    return results


def _write(payload: dict, path: Path) -> None:
    from benchmarks._common import write_json

    write_json(payload, path)


def _compare(spec: Spec, bench: Benchmark, results: list[RunResult], template: str | None) -> None:
    """The comparison per robot, from the written results of its arms (this call's, or those the output
    template names), into each arm's JSON; a robot whose arms are not both written yet is left for later."""
    if bench.pair_fields is None:
        raise SpecError(f"{spec.benchmark} has no paired units: a spec of it cannot pre-register a comparison")
    arm_a, arm_b = spec.comparison.arms
    for robot_arg in spec.robots:
        mine = [r for r in results if r.robot == Path(robot_arg).name or r.robot == robot_arg]
        if not mine:
            continue
        if bench.together:
            paths = [mine[0].out]
        else:
            paths = [output_path(spec, robot_arg, (m,), template) for m in spec.comparison.arms]
        payloads = {p: json.loads(p.read_text()) for p in paths if p.is_file()}
        rows = [r for pl in payloads.values() for r in pl.get("trials", [])]
        if not {arm_a, arm_b} <= {r.get("method") for r in rows}:
            continue
        record = compare(
            spec.comparison,
            [r for r in rows if r.get("method") == arm_a],
            [r for r in rows if r.get("method") == arm_b],
            bench.pair_fields,
        )
        record["complete"] = all(pl.get("complete", True) for pl in payloads.values())
        record["results"] = sorted(p.name for p in payloads)
        for p, pl in payloads.items():
            pl["comparison"] = record
            _write(pl, p)
        print(
            f"[{bench.name}] {mine[0].robot}: {spec.comparison.question} {arm_a} vs {arm_b}: {record['a_only']} vs "
            f"{record['b_only']} discordant of {record['pairs']} pairs, p = {record['p_value']:.3g}: "
            f"{record['answer']}",
            file=sys.stderr,
            flush=True,
        )
