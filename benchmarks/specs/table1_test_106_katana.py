"""Table 1 on the test split, the Katana, a second run with the same code and model as ``table1_test_105_katana``
(no change since, except the dishwasher's mount option, which Table 1 does not use), at a fresh seed offset (106).
Pre-registered before the run, two questions:

1. #23's target, to confirm or refute the 0.97 of offset 105 (0.77 at offset 104, with the older model): does
   ``geometric_refined`` lift, on the 11 test classes the real 6M180's calibration can grasp (all but cd container
   and plate bundle, ``results/harness_calibration_katana_gripper.json``), at least 0.9 of that calibration's
   ceiling (38.6%), i.e. at least 80 of 220 trials?
2. The comparison below (a replication of offset 105's 15 : 8): does refining geometric's grasps hold more often
   under the disturbance than the same grasps unrefined?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_106_katana",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=106,
    out="results/table1_{robot}_{method}_offset106.json",
    comparison=Comparison(
        question="On the novel classes, with the Katana model of 1,000 scenes, does refining geometric's grasps "
        "(geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
