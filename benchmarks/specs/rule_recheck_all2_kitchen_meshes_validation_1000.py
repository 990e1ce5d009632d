"""``GeometricConfig.rule_recheck_scope`` "all" (the default flipped in the commit that runs it), WAM,
``geometric_refined`` only, on fresh validation scenes. The rule and the controls are
``rule_recheck_all2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_kitchen_meshes_validation_1000",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=1000,
    out="results/rule_recheck_all2_kitchen_meshes_validation_1000_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True},
)
