"""The control of ``mirror_cap_table3_test``: ``GeometricConfig.mirror_depth_cap`` off, at the commit before the change,
fresh test racks (offset 146, 10 racks of plates, bowls and mugs, 8 rounds each), the target found by the planner's
segmenter. To be run once, and only if the validation rule of ``mirror_cap_table3_validation`` held.

Not run: the rule of ``mirror_cap_table3_validation`` failed on its second condition (Table 1 validation)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="mirror_cap_control_table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=146,
    out="results/mirror_cap_control_table3_test_{robot}_{method}_offset146.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
