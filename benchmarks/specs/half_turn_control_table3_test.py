"""The control of ``half_turn_table3_test``: ``GeometricConfig.half_turn_twins`` off, at the commit before the flip,
the same test racks (offset 136)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_control_table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=136,
    out="results/half_turn_control_table3_test_{robot}_{method}_offset136.json",
    options={"max_rounds": 8},
)
