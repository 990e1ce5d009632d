"""The control of ``half_turn_table1_validation``: ``GeometricConfig.half_turn_twins`` off, at the commit before the
flip, the same fresh validation scenes (offset 21000)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=21000,
    out="results/half_turn_control_{robot}_{method}.json",
    options={"model": None},
)
