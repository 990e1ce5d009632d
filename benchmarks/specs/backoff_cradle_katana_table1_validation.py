"""``GeometricConfig.backoff_scope`` "cradle" (run at the commit that makes it the default),
``geometric_refined`` only, on the scenes of ``backoff_cradle_control_katana_table1_validation``.
The rule and the controls are ``backoff_cradle_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_katana_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=10000,
    out="results/backoff_cradle_{robot}_{method}.json",
    options={"model": None},
)
