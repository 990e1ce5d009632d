"""``GeometricConfig.target_gap_shape`` "surface" in Table 2's validation kitchen: the scenes of
``table2_validation`` (its control arms), both methods. The question and the rule are
``target_gap_table3_validation``'s."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="target_gap_table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/target_gap_table2_validation_{robot}.json",
    comparison=Comparison(
        question="In the validation kitchen, does refining geometric's grasps (geometric_refined) hold more or less "
        "often under the disturbance than geometric's grasps unrefined, with the checker's surface gap?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
