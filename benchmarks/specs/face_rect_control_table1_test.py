"""The control of ``face_rect_table1_test``: ``GeometricConfig.pinch_face_axes`` "completed", at the commit before the
flip, the same fresh test scenes (offset 367), the Katana's ``geometric_refined``. The comparison is pre-registered
in ``face_rect_table1_test``.

Not run: the rule failed on the Table 1 validation (``face_rect_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_rect_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/face_rect_control_table1_test_{robot}_{method}_offset367.json",
)
