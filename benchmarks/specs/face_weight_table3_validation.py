"""The racks of ``face_weight_table1_validation`` (its docstring): the Katana's validation dishwasher racks from
offset 130 with ``GeometricConfig.pinch_face_weight`` 0.05, beside ``face_weight_control_table3_validation``."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_weight_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=130,
    out="results/face_weight_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
