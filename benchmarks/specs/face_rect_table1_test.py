"""Table 1 on the test split with ``GeometricConfig.pinch_face_axes`` "seen_rectangle"
(``face_rect_table1_validation``), on fresh test scenes (offset 367), the Katana's ``geometric_refined``, beside
``face_rect_control_table1_test`` ("completed", the commit before the flip, the same scenes). To be run only if the
validation rule held. Pre-registered before the run, the one comparison: the robust successes against the control's
(sign test on the discordant scenes); lifts beside it, and #23's target for the Katana (lift at 0.9 of its ceiling).

Not run: the rule failed on the Table 1 validation (``face_rect_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_rect_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/face_rect_table1_test_{robot}_{method}_offset367.json",
)
