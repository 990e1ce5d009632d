"""Table 1 on the test split with refinement's steps of the Katana's rows re-checked by the rule
(``GeometricConfig.rule_closure_required`` on, ``rule_recheck_scope`` "pinch"; ``rule_recheck_table1_validation``),
on scenes no earlier Table 1 test run used (offset 287): the Katana, the 13 novel classes, 20 poses each,
``geometric_refined`` (the default method), beside a control run of the shipped setting
(``rule_recheck_control_table1_test``, at the commit before the flip) on the same scenes. To be run only if the
validation rule of ``rule_recheck_table1_validation`` held. The WAM's plans do not change (its hand has a tripod
table), so it is not run.
Pre-registered before the validation runs, the one comparison: robust success of this run against the control's,
trial by trial (discordant pairs, two-sided sign test); beside it, the Katana's Table 1 lift against 0.9 of its
ceiling (#23)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=287,
    out="results/rule_recheck_table1_test_{robot}_{method}_offset287.json",
)
