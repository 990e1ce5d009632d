"""The control of ``rise_slack_table1_test`` (its docstring): the shipped setting, ``GeometricConfig.rule_rise_slack``
None, at the commit before the flip, on the same test scenes (offset 327). The validation rule failed; it never ran."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rise_slack_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=327,
    out="results/rise_slack_control_table1_test_{robot}_{method}_offset327.json",
)
