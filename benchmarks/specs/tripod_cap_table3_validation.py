"""The capped top for the tripod alone (``top_cap_quantile`` 0.75, ``top_cap_scope`` "tripod") on the dishwasher's 10
validation racks: those of ``target_gap_table3_validation`` (its control). The rule is
``tripod_cap_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_cap_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/tripod_cap_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
