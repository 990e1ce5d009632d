"""The racks' condition of ``open_top_filtered_table1_validation``: ``GeometricConfig.open_top_filtered`` on, the
Katana's validation dishwasher racks from offset 140 (``geometric``), beside
``open_top_filtered_control_table3_validation``."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="open_top_filtered_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=140,
    out="results/open_top_filtered_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
