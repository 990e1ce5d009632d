"""``GeometricConfig.rim_contact_depth`` 0.015 (run at the commit that makes it the default), ``geometric_refined``
only, on the scenes of ``rim_contact_control_terrain_validation_600``. The rule and the controls are
``rim_contact_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_terrain_validation_600",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=600,
    out="results/rim_contact_terrain_validation_600_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",), "model": None},
)
