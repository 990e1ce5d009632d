"""The racks of ``masked_median2_table1_validation``'s pre-registered rule (the control)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median2_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=120,
    out="results/masked_median2_control_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
