"""Table 2 on the test split after the grasp checker's surface gap (``GeometricConfig.target_gap_shape`` "surface",
shipped by the rule of ``target_gap_table3_validation``): clutter (uneven terrain: a cardboard tube or a rock;
kitchen: a plate or a bowl), the target found by the planner's segmenter, 20 trials per target class,
`geometric_refined` (the default method) and `geometric` on the same scenes, at a seed offset no earlier test result
used (106). Pre-registered before the run: #23's target (at least 85% lift per scene kind, robust success beside it),
and the comparison below (a replication of offsets 104 and 105)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test_106",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=106,
    out="results/table2_{robot}_refined_offset106.json",
    comparison=Comparison(
        question="In clutter, with the grasp checker's surface gap, does refining geometric's grasps "
        "(geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
