"""Table 1 on the test split, the Katana, after the grasp checker's surface gap (`target_gap_table1_validation`), on
scenes no earlier Table 1 test run used (offset 127). Pre-registered before the run: #23's target (does
`geometric_refined` lift, on the 11 test classes the real 6M180's calibration can grasp, at least 0.9 of that
calibration's ceiling, 38.6%, i.e. at least 80 of 220 trials?), and the comparison below."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_127_katana",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=127,
    out="results/table1_{robot}_{method}_offset127.json",
    comparison=Comparison(
        question="On the novel classes, on fresh scenes, does refining geometric's grasps (geometric_refined) hold "
        "more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
