"""``GeometricConfig.rule_recheck_scope`` "all" in a fresh validation kitchen (offset 900), ``geometric_refined``
only. The rule and the controls are ``rule_recheck_all_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all_table2_validation_900",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=900,
    out="results/rule_recheck_all_table2_validation_900_{robot}.json",
    options={"max_scenes": 80},
)
