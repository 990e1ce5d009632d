"""Table 2 on the test split with the WAM's refined steps re-checked by the rule
(``GeometricConfig.rule_recheck_scope`` "all"; ``rule_recheck_all2_table1_validation``), on scenes no earlier Table 2
test run used (offset 523): the WAM in the kitchen and terrain clutter, ``geometric_refined``, the target found by the
planner's segmenter, beside a control of the shipped setting ("pinch", ``rule_recheck_all2_control_table2_test``, at
the commit before the flip) on the same scenes. To be run only if the validation rule held. Pre-registered before the
run: the robust successes against the control's (sign test on the discordant scenes), and #23's target (at least 85%
per scene kind, lift and robust reported). The validation rule failed; this spec never
ran."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_table2_test",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=523,
    out="results/rule_recheck_all2_table2_test_{robot}_offset523.json",
    options={"max_scenes": 80},
)
