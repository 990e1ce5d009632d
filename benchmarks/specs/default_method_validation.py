"""Which method should `plan()` and `grasp-opt demo` use by default? Table 1 on the validation split (held-out
training-class scenes and the 16 scanned meshes), 3 poses each, both robots, the three candidate methods on the
same scenes. The pre-registered question: does refinement add to `geometric`'s own grasps (the same seeds,
refined), by the sign test on robust success?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="default_method_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("paper", "geometric", "geometric_refined"),
    trials_per_unit=3,
    seed_offset=3000,
    out="results/default_method_{robot}_{method}.json",
    comparison=Comparison(
        question="On validation, does refining geometric's grasps (geometric_refined) hold more often under the "
        "disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
