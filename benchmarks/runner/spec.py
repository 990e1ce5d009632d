"""What one experiment is, as data: :class:`Spec` (the benchmark, split, robots, methods, seeds, trials, judge
options, output and the pre-registered :class:`Comparison`), read by :func:`benchmarks.runner.run_spec`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Comparison", "Judge", "Spec", "SpecError"]

#: The splits a spec may name (:mod:`benchmarks.splits`; ``user``: a user's mesh).
SPEC_SPLITS = ("test", "validation", "user")


class SpecError(ValueError):
    """A spec that cannot be run as written (an unknown benchmark, option, split or method)."""


@dataclass(frozen=True)
class Judge:
    """How the harness judges: ``target`` (``"segmented"``: the planner's segmenter finds the target;
    ``"oracle"``: the ground-truth mask) and ``grip_force`` (the hand's stall force in N; None: hand.json's)."""

    target: str = "segmented"
    grip_force: float | None = None

    def __post_init__(self):
        if self.target not in ("segmented", "oracle"):
            raise SpecError(f"judge target must be 'segmented' or 'oracle'; got {self.target!r}")
        if self.grip_force is not None and not self.grip_force > 0:
            raise SpecError(f"judge grip_force must be a positive force in N; got {self.grip_force!r}")


@dataclass(frozen=True)
class Comparison:
    """A comparison fixed before the run: ``question`` (what it answers), the two ``arms`` (method names, run on
    the same units), the boolean row field compared (``outcome``) and the ``statistic`` (``"sign_test"``: the
    exact two-sided sign test on the units where the arms differ) at level ``alpha``."""

    question: str
    arms: tuple[str, str]
    outcome: str = "success"
    statistic: str = "sign_test"
    alpha: float = 0.05

    def __post_init__(self):
        if len(self.arms) != 2 or self.arms[0] == self.arms[1]:
            raise SpecError(f"a comparison has two different arms; got {self.arms!r}")
        if self.statistic != "sign_test":
            raise SpecError(f"statistic must be 'sign_test'; got {self.statistic!r}")
        if not 0 < self.alpha < 1:
            raise SpecError(f"alpha must lie in (0, 1); got {self.alpha!r}")


@dataclass(frozen=True)
class Spec:
    """One experiment.

    - ``name``: what the spec is called (recorded in every result it writes).
    - ``benchmark``: the module under ``benchmarks/`` whose ``BENCHMARK`` runs the units (``table1``, ``table2``,
      ``table3``, ``harness_calibration``).
    - ``split``: ``test``, ``validation`` or ``user`` (:mod:`benchmarks.splits`); a test run is guarded by
      :func:`benchmarks.splits.check_test_run`.
    - ``robots``, ``methods``: each robot is run with the methods (one result per robot and method where the
      benchmark runs methods apart, one per robot where it runs them on the same scenes together).
    - ``trials_per_unit``: trials per unit of the benchmark (per object class for Table 1 and the calibration's
      poses, per target class for Table 2, racks for Table 3).
    - ``seed_offset``: added to every scene seed (a test run needs one no earlier result of its configuration
      used, and scenes none of them ran: consecutive offsets share most scenes).
    - ``judge``: :class:`Judge`.
    - ``out``: the result JSON, a template of ``{name}``, ``{benchmark}``, ``{robot}``, ``{method}`` (the run's
      methods joined by ``-``); the trial log is ``<out>.trials.jsonl`` beside it.
    - ``comparison``: the pre-registered :class:`Comparison`, computed into the JSON of both arms, or None.
    - ``options``: the benchmark's own settings (each benchmark lists the ones it takes).
    """

    name: str
    benchmark: str
    split: str
    robots: tuple[str, ...]
    methods: tuple[str, ...]
    trials_per_unit: int
    seed_offset: int = 0
    judge: Judge = field(default_factory=Judge)
    out: str = "results/{benchmark}_{robot}_{method}.json"
    comparison: Comparison | None = None
    options: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        if self.split not in SPEC_SPLITS:
            raise SpecError(f"split must be one of {', '.join(SPEC_SPLITS)}; got {self.split!r}")
        if not self.robots:
            raise SpecError("a spec names at least one robot")
        if self.trials_per_unit < 1 or self.seed_offset < 0:
            raise SpecError("trials_per_unit must be >= 1 and seed_offset >= 0")
        if self.comparison is not None and not set(self.comparison.arms) <= set(self.methods):
            raise SpecError(f"the comparison's arms {self.comparison.arms} are not among the methods {self.methods}")

    def as_dict(self) -> dict:
        """The spec as JSON-ready data (what a result records of it)."""
        from dataclasses import asdict

        d = asdict(self)
        d["options"] = dict(self.options)
        return d
