"""Table 2's kitchen on the validation split: clutter scenes at held-out seeds (from
``benchmarks.table2.VALIDATION_KITCHEN_SEED_BASE``) whose target is a plate or a bowl and whose other objects are
training classes only (plates, bowls, blocks), the target found by the planner's segmenter, 20 trials per target
class, `geometric` and `geometric_refined` on the same scenes. On the test split refinement held less often in the
kitchen than geometric's own grasps at both offsets (robust 24 against 32 of 48, 27 against 34 of 52) while it held
more on the terrain; this run asks the same on validation, where a cause may be looked for. Pre-registered: does
refining geometric's grasps hold more or less often in the validation kitchen (robust success, exact sign test on
the scenes where the two differ)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/table2_validation_{robot}.json",
    comparison=Comparison(
        question="In the validation kitchen, does refining geometric's grasps (geometric_refined) hold more or less "
        "often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
