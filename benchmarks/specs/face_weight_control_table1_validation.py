"""The control of ``face_weight_table1_validation`` (its docstring): the shipped setting,
``GeometricConfig.pinch_face_weight`` 0, at the commit before the flip, on the same scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_weight_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=15000,
    out="results/face_weight_control_{robot}_{method}.json",
    options={"model": None},
)
