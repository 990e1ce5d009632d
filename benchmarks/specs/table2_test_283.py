"""Table 2 on the test split after the tripod's back-off bound (`tripod_backoff_table1_validation`), on scenes no
earlier Table 2 test run used (offset 283): clutter (uneven terrain: a cardboard tube or a rock; kitchen: a plate or
a bowl), the target found by the planner's segmenter, 20 trials per target class, `geometric_refined` (the default
method) and `geometric` on the same scenes. Pre-registered before the run: #23's target (at least 85% lift per scene
kind, robust success beside it), and the comparison below."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test_283",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=283,
    out="results/table2_{robot}_refined_offset283.json",
    comparison=Comparison(
        question="In clutter, on fresh scenes, does refining geometric's grasps (geometric_refined) hold more often "
        "under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
