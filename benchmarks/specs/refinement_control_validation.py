"""Is refinement's gain the optimisation, or any movement of the same size? Table 1 on the validation split
(held-out training-class scenes and the 16 scanned meshes), 6 poses each, both robots, on the same scenes:
`geometric` (the seeds unrefined), `geometric_refined` (the seeds refined) and `geometric_random_step` (the
control: each accepted step replaced by one of the same length in a random direction that passes the same exact
re-check, so the same rows move as far). Fresh validation seeds (offset 5000). The pre-registered question, by
the sign test on robust success: does `geometric_refined` hold more often than the random-step control?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="refinement_control_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric", "geometric_refined", "geometric_random_step"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/refinement_control_{robot}_{method}.json",
    comparison=Comparison(
        question="On validation, do geometric's grasps refined by the optimisation (geometric_refined) hold more "
        "often under the disturbance than the same seeds moved by a random step of the same length "
        "(geometric_random_step)?",
        arms=("geometric_refined", "geometric_random_step"),
        outcome="robust_success",
    ),
)
