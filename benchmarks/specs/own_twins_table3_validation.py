"""The racks condition of ``own_twins_table1_validation`` (``GeometricConfig.own_pixels_by_twin`` on): the Katana's
validation dishwasher racks from offset 180 (racks 2070180-2070189, ``geometric``), beside
``own_twins_control_table3_validation`` (the commit before the flip, the same racks). The rule is pre-registered in
``own_twins_table1_validation``: no fewer items unloaded than the control.

Not run: the rule failed on the Table 1 validation (``own_twins_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=180,
    out="results/own_twins_table3_validation_{robot}_{method}_offset180.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
