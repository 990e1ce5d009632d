"""Does the side family help `geometric`? Table 1 on the validation split (held-out training-class scenes and the
16 scanned meshes), 3 poses each, both robots, `geometric` and `geometric_side` (the side grasps ranked with the
top-down ones) on the same scenes as the default-method run (seed offset 3000). The pre-registered question, by
the sign test on robust success: does `geometric_side` hold more often than `geometric`?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="side_grasps_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric", "geometric_side"),
    trials_per_unit=3,
    seed_offset=3000,
    out="results/side_grasps_{robot}_{method}.json",
    comparison=Comparison(
        question="On validation, do geometric's grasps with the side family ranked in (geometric_side) hold more "
        "often under the disturbance than geometric's top-down grasps alone?",
        arms=("geometric", "geometric_side"),
        outcome="robust_success",
    ),
)
