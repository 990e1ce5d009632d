"""Control of ``masked_median2_table1_validation`` (its docstring holds the pre-registered rule): the shipped
setting, ``GeometricConfig.masked_median_px`` None, at the commit before the flip, on the same scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median2_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=14000,
    out="results/masked_median2_control_{robot}_{method}.json",
    options={"model": None},
)
