"""Table 1 on the validation split (held-out training-class scenes and the 16 scanned meshes), 4 poses each, both
robots, the paper's method and the geometric one on the same scenes: where methods and settings are chosen."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("paper", "geometric"),
    trials_per_unit=4,
    out="results/validation_{robot}_{method}.json",
    comparison=Comparison(
        question="On validation, does the paper's learned score lift more often than the geometric method?",
        arms=("paper", "geometric"),
    ),
)
