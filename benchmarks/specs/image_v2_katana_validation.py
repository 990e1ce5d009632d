"""The Katana arm of `image_v2_validation` (see its question and rule)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="image_v2_katana_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("paper",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/image_v2_{robot}_{method}.json",
    options={"model": "models/katana_gripper_img2.json"},
)
