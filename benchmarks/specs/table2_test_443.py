"""Table 2 on the test split after the rows whose contacts do not cradle the body are bounded against backing off in a
refinement (``GeometricConfig.backoff_scope`` "cradle"; ``backoff_cradle_table1_validation``), on scenes no earlier
Table 2 test run used (offset 443): the WAM in the kitchen and terrain clutter, ``geometric`` and
``geometric_refined`` on the same scenes, the target found by the planner's segmenter. To be run only if the
validation rule held (the "all" scope these specs first named failed its rule and never ran them). Pre-registered
before the run: #23's target (at least 85% per scene kind, lift and robust reported) and the comparison below."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test_443",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=443,
    out="results/table2_{robot}_refined_offset443.json",
    comparison=Comparison(
        question="In clutter, on fresh scenes, with the non-cradling rows bounded against backing off, does refining "
        "geometric's grasps (geometric_refined) hold more often under the disturbance than geometric's grasps"
        " unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
