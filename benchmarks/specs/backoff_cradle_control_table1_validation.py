"""The control of ``backoff_cradle_table1_validation``: the shipped setting (``backoff_scope`` "tripod")
on the same scenes, ``geometric_refined`` only. The rule is ``backoff_cradle_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=10000,
    out="results/backoff_cradle_control_{robot}_{method}.json",
    options={"model": None},
)
