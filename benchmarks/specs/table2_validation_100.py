"""The validation kitchen at offset 100 (seeds from 2,060,100), training-class neighbours only: the control of
``kitchen_meshes_validation_100`` on the same seeds (its docstring holds the question)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_validation_100",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=100,
    out="results/table2_validation_100_{robot}.json",
    options={"max_scenes": 80},
    comparison=Comparison(
        question="In the validation kitchen (offset 100), does refining geometric's grasps (geometric_refined) lift "
        "less often than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="success",
    ),
)
