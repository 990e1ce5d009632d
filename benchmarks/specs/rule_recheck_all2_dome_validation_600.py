"""``GeometricConfig.rule_recheck_scope`` "all" (the default flipped in the commit that runs it), WAM,
``geometric_refined`` only, on fresh validation scenes. The rule and the controls are
``rule_recheck_all2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_dome_validation_600",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=30,
    seed_offset=600,
    out="results/rule_recheck_all2_dome_600_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",), "model": None},
)
