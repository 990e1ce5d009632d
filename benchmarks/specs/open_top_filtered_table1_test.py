"""The test split for ``GeometricConfig.open_top_filtered`` (run only if ``open_top_filtered_table1_validation``'s
rule held): the Katana's ``geometric_refined`` on fresh test scenes (offset 287, 13 novel classes x 20), at the flip
commit, beside ``open_top_filtered_control_table1_test`` (the same scenes at the commit before it). The one
pre-registered comparison: robust success, trial by trial, sign test."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="open_top_filtered_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=287,
    out="results/open_top_filtered_table1_test_{robot}_{method}_offset287.json",
)
