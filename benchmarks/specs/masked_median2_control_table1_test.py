"""Control of ``masked_median2_table1_test`` (its docstring holds the pre-registered comparison): the raw depths
(``GeometricConfig.masked_median_px`` None), at the commit before the flip, on the same test scenes (offset 227)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median2_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=227,
    out="results/masked_median2_control_table1_test_{robot}_{method}_offset227.json",
)
