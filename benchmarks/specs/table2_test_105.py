"""Table 2 on the test split after geometric's lift test and side fallback (`lift_test_validation`): clutter
(uneven terrain: a cardboard tube or a rock; kitchen: a plate or a bowl), the target found by the planner's
segmenter, 20 trials per target class, `geometric_refined` (the default method) and `geometric` on the same scenes,
at a seed offset no earlier test result used (105). Pre-registered before the run: #23's target (at least 85% lift
per scene kind, robust success beside it), and the comparison below (a replication of offset 104)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test_105",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=105,
    out="results/table2_{robot}_refined_offset105.json",
    comparison=Comparison(
        question="In clutter, with geometric's lift test and side fallback, does refining geometric's grasps "
        "(geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
