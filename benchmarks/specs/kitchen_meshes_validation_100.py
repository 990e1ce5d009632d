"""``kitchen_meshes_validation`` on 45 more validation kitchens (offset 100: seeds from 2,060,100), beside
``table2_validation_100`` on the same seeds without the mesh neighbours. Why: the first 45 mesh-neighbour kitchens
gave ``geometric`` 34 lifts against ``geometric_refined``'s 29 (6 : 1, p = 0.125), and the same seeds without the
meshes draw the same target objects (in other places): there refinement lifted 4 of the 5 targets it lost with the
meshes. Pre-registered question, no shipping rule: does refinement lift less often than the rule on these scenes,
and is the gap larger with the mesh neighbours than without them (the discordant pairs of the two runs)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="kitchen_meshes_validation_100",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=100,
    out="results/kitchen_meshes_validation_100_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True},
    comparison=Comparison(
        question="In a validation kitchen with mesh neighbours (offset 100), does refining geometric's grasps "
        "(geometric_refined) lift less often than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="success",
    ),
)
