"""The control of ``open_top_filtered_table1_test``: ``GeometricConfig.open_top_filtered`` off, at the commit before
the flip, on the same fresh test scenes (offset 287)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="open_top_filtered_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=287,
    out="results/open_top_filtered_control_table1_test_{robot}_{method}_offset287.json",
)
