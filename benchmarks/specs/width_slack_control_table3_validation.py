"""The control of ``width_slack_table3_validation``: the shipped setting (``pinch_width_slack`` 0) on the same
validation racks (10 from offset 100), run at the commit before the variant's flip."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="width_slack_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=100,
    out="results/width_slack_control_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
