"""The control of ``half_turn_table3_validation``: ``GeometricConfig.half_turn_twins`` off, at the commit before the
flip, the same validation racks (offset 150)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=150,
    out="results/half_turn_control_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
