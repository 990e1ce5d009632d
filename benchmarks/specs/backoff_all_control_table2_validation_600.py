"""The control of ``backoff_all_table2_validation_600``: the shipped setting (``backoff_scope`` "tripod")
on the same scenes, ``geometric_refined`` only. The rule is ``backoff_all_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_all_control_table2_validation_600",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=600,
    out="results/backoff_all_control_table2_validation_600_{robot}.json",
    options={"max_scenes": 80, "model": None},
)
