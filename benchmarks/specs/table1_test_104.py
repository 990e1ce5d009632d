"""Table 1 on the test split with the wall pinches (both robots, the 13 novel classes, 20 poses each):
`geometric` and `geometric_refined`, the default method, on the same scenes, at a seed offset no earlier test result
used (104; 103 was the run before the wall pinches moved after the section grasps); the executed grasps' families
per class. Pre-registered before the run: does refining geometric's grasps hold more often under the disturbance than
the same grasps unrefined (robust success, exact sign test on the scenes where the two differ)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_104",
    benchmark="table1",
    split="test",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=104,
    out="results/table1_{robot}_{method}_offset104.json",
    comparison=Comparison(
        question="On the novel classes, does refining geometric's grasps (geometric_refined) hold more often under "
        "the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
