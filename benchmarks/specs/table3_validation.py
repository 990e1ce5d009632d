"""Table 3 on the validation split: katana_gripper unloading 10 validation racks (plates and bowls only, the
training classes; seeds from ``benchmarks.table3.VALIDATION_RACK_SEED_BASE``), at most 8 rounds each, the geometric
method, the target found by the planner's segmenter: where the dishwasher's choices are made."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8},
)
