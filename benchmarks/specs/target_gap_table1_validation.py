"""``GeometricConfig.target_gap_shape`` "surface" on Table 1's validation split: the scenes, models and method of
``lift_test_validation`` (offset 5000, 6 poses each, ``geometric_refined``), its control arms. The question and the
rule are ``target_gap_table3_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="target_gap_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/target_gap_{robot}_{method}.json",
)
