"""Table 2 on the test split after the fingers' approach check (`fingers_solid_table1_validation`), on scenes no
earlier Table 2 test run used (offset 363): the WAM in the kitchen and terrain clutter, `geometric` and
`geometric_refined` on the same scenes, the target found by the planner's segmenter. Pre-registered before the run:
#23's target (at least 85% per scene kind, lift and robust reported) and the comparison below. (On the validation
terrain the change held 33 of 47 against 31, 2 : 0; the validation kitchen was unchanged.)"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test_363",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=363,
    out="results/table2_{robot}_refined_offset363.json",
    comparison=Comparison(
        question="In clutter, on fresh scenes, with the fingers kept out of the neighbours on the approach, does "
        "refining geometric's grasps (geometric_refined) hold more often under the disturbance than geometric's "
        "grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
