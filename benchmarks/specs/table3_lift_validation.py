"""The dishwasher's validation racks with geometric's lift test and side fallback (see `lift_test_validation`):
the 10 racks of `table3_mount0_validation` (its control arm: the same racks, mount and code but for the change).
The pre-registered rule: the change ships unless it unloads fewer items on these racks than the control by more
than one item in ten racks (a count, plates and bowls together), where the Table 1 rule of `lift_test_validation`
also holds."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_lift_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/table3_lift_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
