"""Table 1 on the test split with the Katana model of 1,000 training scenes (robust labels, within-scene fit;
shipped after `katana_model_validation`): the Katana, the 13 novel classes, 20 poses each, `geometric` and
`geometric_refined` on the same scenes, at a seed offset no earlier Katana test result used (105). Pre-registered
before the run: does refining geometric's grasps hold more often under the disturbance than the same grasps
unrefined (robust success, exact sign test on the scenes where the two differ)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_105_katana",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=105,
    out="results/table1_{robot}_{method}_offset105.json",
    comparison=Comparison(
        question="On the novel classes, with the Katana model of 1,000 scenes, does refining geometric's grasps "
        "(geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
