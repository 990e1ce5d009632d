"""The open fingers kept out of the neighbours on the straight approach, on the dishwasher's validation racks: those
of ``tripod_cap_table3_validation`` (its control). The rule is ``fingers_solid_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_solid_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/fingers_solid_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
