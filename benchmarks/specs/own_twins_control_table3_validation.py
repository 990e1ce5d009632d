"""The control of ``own_twins_table3_validation``: ``GeometricConfig.own_pixels_by_twin`` off, at the commit before
the flip, the Katana's validation racks from offset 180 (``geometric``). The rule is pre-registered in
``own_twins_table1_validation``.

Not run: the rule failed on the Table 1 validation (``own_twins_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_control_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=180,
    out="results/own_twins_control_table3_validation_{robot}_{method}_offset180.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
