"""The control of ``wall_ik80_table3_validation``: ``GeometricConfig.wall_max_ik`` 40, at the commit before the
change, the same validation racks (offset 160)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=160,
    out="results/wall_ik80_control_table3_validation_{robot}_{method}_offset160.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
