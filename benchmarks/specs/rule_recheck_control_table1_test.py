"""The control of ``rule_recheck_table1_test`` (its docstring): the shipped setting,
``GeometricConfig.rule_closure_required`` off, at the commit before the flip, on the same test scenes (offset 287)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=287,
    out="results/rule_recheck_control_table1_test_{robot}_{method}_offset287.json",
)
