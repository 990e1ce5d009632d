"""``GeometricConfig.backoff_scope`` "cradle" (run at the commit that makes it the default),
``geometric_refined`` only, on the scenes of ``backoff_cradle_control_terrain_validation_500``.
The rule and the controls are ``backoff_cradle_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_terrain_validation_500",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=500,
    out="results/backoff_cradle_terrain_validation_500_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",), "model": None},
)
