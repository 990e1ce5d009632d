"""The control of ``face_rect_table1_validation``: ``GeometricConfig.pinch_face_axes`` "completed", at the commit
before the flip, the same fresh Table 1 validation scenes (offset 24001), the Katana's ``geometric_refined``. The rule
is pre-registered in ``face_rect_table1_validation``.

Measured: robust 41 of 114, lifts 56."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_rect_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=24001,
    out="results/face_rect_control_table1_validation_{robot}_{method}_offset24001.json",
    options={"model": None},
)
