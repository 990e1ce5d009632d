"""Table 1 on the test split with the WAM's refined steps re-checked by the rule
(``GeometricConfig.rule_recheck_scope`` "all"; ``rule_recheck_all2_table1_validation``), on fresh test scenes (offset
307), the WAM's ``geometric_refined``, beside a control of the shipped setting ("pinch",
``rule_recheck_all2_control_table1_test``, at the commit before the flip) on the same scenes. To be run only if the
validation rule of ``rule_recheck_all2_table1_validation`` held. The Katana's plans do not change, so it is not run.
Pre-registered before the run: the robust successes against the control's (sign test on the discordant scenes), and
#22's Table 1 targets (lift >= 85%, robust >= 76%). The validation rule failed; this spec never
ran."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=307,
    out="results/rule_recheck_all2_table1_test_{robot}_{method}_offset307.json",
)
