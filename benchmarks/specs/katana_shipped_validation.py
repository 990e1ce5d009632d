"""The shipped Katana model (image classifier on image features version 2) with `geometric_refined` on the
validation scenes of `katana_model_validation` (offset 5000, 6 poses each), at the code before geometric's lift
test: the control arm of `lift_test_validation` for the Katana (the WAM's is `wam_shipped_validation`)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="katana_shipped_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/katana_shipped_{robot}_{method}.json",
)
