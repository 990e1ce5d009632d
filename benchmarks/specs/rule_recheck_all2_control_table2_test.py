"""The control of ``rule_recheck_all2_table2_test`` (its docstring): the shipped setting,
``GeometricConfig.rule_recheck_scope`` "pinch", at the commit before the flip, on the same test scenes (offset 523)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_control_table2_test",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=523,
    out="results/rule_recheck_all2_control_table2_test_{robot}_offset523.json",
    options={"max_scenes": 80},
)
