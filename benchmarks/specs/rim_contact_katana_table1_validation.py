"""``GeometricConfig.rim_contact_depth`` 0.015 (run at the commit that makes it the default), ``geometric_refined``
only, on the scenes of ``rim_contact_control_katana_table1_validation``. The rule and the controls are
``rim_contact_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_katana_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=11000,
    out="results/rim_contact_{robot}_{method}.json",
    options={"model": None},
)
