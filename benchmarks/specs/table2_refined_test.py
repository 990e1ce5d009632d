"""Table 2 on the test split with the default method: clutter (uneven terrain: a cardboard tube or a rock;
kitchen: a plate or a bowl), the target found by the planner's segmenter, 20 trials per target class,
`geometric_refined` (the default method, chosen on validation) and `geometric` on the same scenes, at a seed
offset no earlier test result used (104). Pre-registered before the run: in clutter, does refining geometric's
grasps hold more often under the disturbance than the same grasps unrefined (robust success, exact sign test on
the scenes where the two differ)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_refined_test",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=104,
    out="results/table2_{robot}_refined_offset104.json",
    comparison=Comparison(
        question="In clutter, does refining geometric's grasps (geometric_refined) hold more often under the "
        "disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
