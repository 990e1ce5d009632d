"""Benchmarks as specs run by one runner: a :class:`Spec` (one file under ``benchmarks/specs/``) says what to run;
:func:`run_spec` does the arguments' work, the test-split guard, resume from the trial log, progress, the JSON with
its provenance and the pre-registered :class:`Comparison`."""

from benchmarks.runner.compare import compare, sign_test_p
from benchmarks.runner.run import Benchmark, Prepared, RunResult, load_spec, output_path, run_spec
from benchmarks.runner.spec import Comparison, Judge, Spec, SpecError

__all__ = [
    "Benchmark",
    "Comparison",
    "Judge",
    "Prepared",
    "RunResult",
    "Spec",
    "SpecError",
    "compare",
    "load_spec",
    "output_path",
    "run_spec",
    "sign_test_p",
]
