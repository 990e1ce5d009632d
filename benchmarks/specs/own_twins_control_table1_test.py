"""The control of ``own_twins_table1_test``: ``GeometricConfig.own_pixels_by_twin`` off, at the commit before the
flip, the same fresh test scenes (offset 367), the Katana's ``geometric_refined``. The comparison is pre-registered in
``own_twins_table1_test``.

Not run: the rule failed on the Table 1 validation (``own_twins_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/own_twins_control_table1_test_{robot}_{method}_offset367.json",
)
