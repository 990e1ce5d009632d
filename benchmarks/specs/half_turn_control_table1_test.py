"""The control of ``half_turn_table1_test``: ``GeometricConfig.half_turn_twins`` off, at the commit before the flip,
the same test scenes (offset 347)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=347,
    out="results/half_turn_control_table1_test_{robot}_{method}_offset347.json",
)
