"""The control of ``rule_recheck_all2_table1_test`` (its docstring): the shipped setting,
``GeometricConfig.rule_recheck_scope`` "pinch", at the commit before the flip, on the same test scenes (offset 307)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=307,
    out="results/rule_recheck_all2_control_table1_test_{robot}_{method}_offset307.json",
)
