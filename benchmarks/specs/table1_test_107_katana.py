"""Table 1 on the test split, the Katana, after geometric's lift test and side fallback (`lift_test_validation`),
at a fresh seed offset (107). Pre-registered before the run: #23's target (does `geometric_refined` lift, on the
11 test classes the real 6M180's calibration can grasp, at least 0.9 of that calibration's ceiling, 38.6%, i.e. at
least 80 of 220 trials?), and the comparison below (a replication of offsets 105 and 106)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_107_katana",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=107,
    out="results/table1_{robot}_{method}_offset107.json",
    comparison=Comparison(
        question="On the novel classes, with geometric's lift test and side fallback, does refining geometric's "
        "grasps (geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
