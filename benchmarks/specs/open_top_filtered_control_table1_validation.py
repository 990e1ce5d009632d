"""The control of ``open_top_filtered_table1_validation``: ``GeometricConfig.open_top_filtered`` off (the shipped
setting), at the commit before the flip, on the same fresh validation scenes (offset 16000)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="open_top_filtered_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=16000,
    out="results/open_top_filtered_control_{robot}_{method}.json",
    options={"model": None},
)
