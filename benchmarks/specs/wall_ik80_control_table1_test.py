"""The control of ``wall_ik80_table1_test``: ``GeometricConfig.wall_max_ik`` 40, at the commit before the change,
the same test scenes (offset 367).

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/wall_ik80_control_table1_test_{robot}_{method}_offset367.json",
)
