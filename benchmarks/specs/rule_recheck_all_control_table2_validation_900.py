"""The control of ``rule_recheck_all_table2_validation_900``: the shipped setting (``rule_recheck_scope`` "pinch"), at
the commit before the flip, in the same fresh validation kitchen (offset 900)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all_control_table2_validation_900",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=900,
    out="results/rule_recheck_all_control_table2_validation_900_{robot}.json",
    options={"max_scenes": 80},
)
