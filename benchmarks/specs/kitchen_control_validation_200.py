"""Is refinement's direction what loses the kitchen's lifts, or any move of that length? In the validation kitchens
``geometric_refined`` lifts less than ``geometric`` (``table2_validation_100``: 29 against 35;
``kitchen_meshes_validation_100``: 28 against 34). Replayed on those 90 scenes before this spec was written,
``geometric_random_step`` (each accepted step replaced by one of the same length in a random direction that passes
the same re-check) lifted 34 and 32: close to the rule, well above refinement. This run asks the same on 45 fresh
validation kitchens (offset 200: seeds from 2,060,200), training-class neighbours only, the three methods on the
same scenes. Pre-registered question, no shipping rule: does refinement's step lift less often than the random step
of the same length (sign test on the scenes where the two differ)? Its twin with mesh neighbours is
``kitchen_meshes_control_validation_200``."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="kitchen_control_validation_200",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined", "geometric_random_step"),
    trials_per_unit=20,
    seed_offset=200,
    out="results/kitchen_control_validation_200_{robot}.json",
    options={"max_scenes": 80},
    comparison=Comparison(
        question="In the validation kitchen (offset 200), does refinement's step (geometric_refined) lift less often "
        "than a random step of the same length (geometric_random_step)?",
        arms=("geometric_random_step", "geometric_refined"),
        outcome="success",
    ),
)
