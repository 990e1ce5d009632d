"""The control of ``rule_recheck_table1_validation``: the shipped setting (``GeometricConfig.rule_closure_required``
off), at the commit before the flip, on the same fresh validation scenes (offset 17000)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=17000,
    out="results/rule_recheck_control_{robot}_{method}.json",
    options={"model": None},
)
