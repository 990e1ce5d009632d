"""The Table 1 condition of ``mirror_cap_table3_validation`` (``GeometricConfig.mirror_depth_cap`` on):
fresh Table 1 validation scenes (offset 22001, ``geometric_refined``), both robots, the WAM's arm run only where its
completions change on these scenes (the rule is pre-registered in ``mirror_cap_table3_validation``: at least as many
robust successes gained as lost).

Run for the Katana only: 44 robust against the control's 46 (0 gained, 2 lost); the WAM's arm was not run, the
rule having failed."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="mirror_cap_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper", "wam_barrett"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=22001,
    out="results/mirror_cap_table1_validation_{robot}_{method}_offset22001.json",
    options={"model": None},
)
