"""The control of ``rise_slack_table1_validation``: the shipped setting (``GeometricConfig.rule_rise_slack`` None),
at the commit before the flip, on the same fresh validation scenes (offset 20000)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rise_slack_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=20000,
    out="results/rise_slack_control_{robot}_{method}.json",
    options={"model": None},
)
