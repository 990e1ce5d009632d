"""The Table 1 condition of ``wall_ik80_table3_validation`` (``GeometricConfig.wall_max_ik`` 80): the Katana's
``geometric_refined`` on fresh Table 1 validation scenes (offset 22000), beside ``wall_ik80_control_table1_validation``
(the commit before the change, same scenes). The rule is pre-registered in ``wall_ik80_table3_validation``: here, at
least as many robust successes gained as lost.

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=22000,
    out="results/wall_ik80_table1_validation_{robot}_{method}_offset22000.json",
    options={"model": None},
)
