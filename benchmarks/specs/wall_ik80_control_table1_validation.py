"""The control of ``wall_ik80_table1_validation``: ``GeometricConfig.wall_max_ik`` 40, at the commit before the
change, the same Table 1 validation scenes (offset 22000).

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=22000,
    out="results/wall_ik80_control_table1_validation_{robot}_{method}_offset22000.json",
    options={"model": None},
)
