"""The control of ``face_weight_table1_test`` (its docstring): the shipped setting,
``GeometricConfig.pinch_face_weight`` 0, at the commit before the flip, on the same test scenes (offset 267)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_weight_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=267,
    out="results/face_weight_control_table1_test_{robot}_{method}_offset267.json",
)
