"""The control of ``face_rect_table3_validation``: ``GeometricConfig.pinch_face_axes`` "completed", at the commit
before the flip, the Katana's validation racks from offset 180 (``geometric``). The rule is pre-registered in
``face_rect_table1_validation``.

Not run: the rule failed on the Table 1 validation (``face_rect_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_rect_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=180,
    out="results/face_rect_control_table3_validation_{robot}_{method}_offset180.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
