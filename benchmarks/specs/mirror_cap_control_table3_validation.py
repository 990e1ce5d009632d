"""The control of ``mirror_cap_table3_validation``: ``GeometricConfig.mirror_depth_cap`` off, at the commit before
the change, the same validation racks (offset 170)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="mirror_cap_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=170,
    out="results/mirror_cap_control_table3_validation_{robot}_{method}_offset170.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
