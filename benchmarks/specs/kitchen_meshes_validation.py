"""A validation kitchen whose other objects are drawn from the training classes and the small validation meshes
(``mesh_neighbours``: the cans, the fruit, the cups, the cube, the sponge), as the test kitchen's are from the
training classes, mugs and apples: the targets are plates and bowls in both. Why: on the test kitchen refinement has
lifted less than the rule alone three times (54 against 65% at offset 203, 69 against 83% at 283, 70 against 81% at
363), and the validation kitchen (training-class neighbours only) has never shown it (26 against 26). Pre-registered
question, no shipping rule: on these scenes, does ``geometric_refined`` lift (and hold) less often than
``geometric``? If it does, these scenes are where the next change to refinement is chosen."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="kitchen_meshes_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/kitchen_meshes_validation_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True},
    comparison=Comparison(
        question="In a validation kitchen with mesh neighbours, does refining geometric's grasps (geometric_refined) "
        "lift less often than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="success",
    ),
)
