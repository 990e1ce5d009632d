"""Table 1 on the test split with the Katana's refined steps kept from rising (``GeometricConfig.rule_rise_slack`` 0;
``rise_slack_table1_validation``), on fresh test scenes (offset 327), the Katana's ``geometric_refined``, beside a
control of the shipped setting (None, ``rise_slack_control_table1_test``, at the commit before the flip) on the same
scenes. To be run only if the validation rule of ``rise_slack_table1_validation`` held. The WAM's plans do not change
(its rows are not re-checked), so it is not run. Pre-registered before the run: the robust successes against the
control's (sign test on the discordant scenes), and #23's target for the Katana (lift at 0.9 of its ceiling).
The validation rule failed; it never ran."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rise_slack_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=327,
    out="results/rise_slack_table1_test_{robot}_{method}_offset327.json",
)
