"""The control of ``own_twins_table1_validation``: ``GeometricConfig.own_pixels_by_twin`` off, at the commit before
the flip, the same fresh Table 1 validation scenes (offset 25001), the Katana's ``geometric_refined``. The rule is
pre-registered in ``own_twins_table1_validation``.

Measured: robust 40 of 114, lifts 53."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=25001,
    out="results/own_twins_control_table1_validation_{robot}_{method}_offset25001.json",
    options={"model": None},
)
