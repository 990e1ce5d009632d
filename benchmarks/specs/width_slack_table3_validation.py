"""``width_slack_table1_validation``'s variant (``pinch_width_slack`` 0.0045 m) on the Katana's validation dishwasher
racks (10 racks from offset 100, which no other run used), ``geometric`` as Table 3 runs it; pre-registered there:
the variant must unload no fewer items than ``width_slack_control_table3_validation``."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="width_slack_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=100,
    out="results/width_slack_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
