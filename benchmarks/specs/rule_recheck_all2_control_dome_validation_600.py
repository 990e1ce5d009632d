"""The control of ``rule_recheck_all2_dome_validation_600``: the shipped setting
(``GeometricConfig.rule_recheck_scope`` "pinch"), at the commit before the flip, on the same fresh validation scenes.
The rule is ``rule_recheck_all2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_control_dome_validation_600",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=30,
    seed_offset=600,
    out="results/rule_recheck_all2_control_dome_600_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",), "model": None},
)
