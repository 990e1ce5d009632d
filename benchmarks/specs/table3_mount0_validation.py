"""The control arm of ``table3_mount_validation`` (see its question and rule): the same 10 validation racks with
the Katana on the table scenes' mount (``mount_raise_m`` = 0)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_mount0_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/table3_mount0_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
