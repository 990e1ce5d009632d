"""The control of ``width_slack_table1_validation``: the shipped setting (``pinch_width_slack`` 0) on the same fresh
Table 1 validation scenes (offset 12000, both robots), run at the commit before the variant's flip."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="width_slack_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=12000,
    out="results/width_slack_control_{robot}_{method}.json",
    options={"model": None},
)
