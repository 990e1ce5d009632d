"""The control of ``rule_recheck_all2_table2_validation_1000``: the shipped setting
(``GeometricConfig.rule_recheck_scope`` "pinch"), at the commit before the flip, on the same fresh validation scenes.
The rule is ``rule_recheck_all2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_control_table2_validation_1000",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=1000,
    out="results/rule_recheck_all2_control_table2_validation_1000_{robot}.json",
    options={"max_scenes": 80},
)
