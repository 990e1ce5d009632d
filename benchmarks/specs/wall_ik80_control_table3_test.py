"""The control of ``wall_ik80_table3_test``: ``GeometricConfig.wall_max_ik`` 40, at the commit before the change,
the same test racks (offset 146).

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_control_table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=146,
    out="results/wall_ik80_control_table3_test_{robot}_{method}_offset146.json",
    options={"max_rounds": 8},
)
