"""The control of ``rule_recheck_all2_terrain_validation_700``: the shipped setting
(``GeometricConfig.rule_recheck_scope`` "pinch"), at the commit before the flip, on the same fresh validation scenes.
The rule is ``rule_recheck_all2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_control_terrain_validation_700",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=700,
    out="results/rule_recheck_all2_control_terrain_validation_700_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",)},
)
