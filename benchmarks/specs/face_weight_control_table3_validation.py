"""The control racks of ``face_weight_table1_validation`` (its docstring): the shipped setting,
``GeometricConfig.pinch_face_weight`` 0, at the commit before the flip, on the same racks (offset 130)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_weight_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=130,
    out="results/face_weight_control_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
