"""A solve's reach 1 cm (``NeighbourhoodSizes.reach_m`` 0.01) on Table 2's validation
terrain (the scenes of ``tripod_backoff_terrain_validation``, its ``geometric_refined`` arm the control),
``geometric_refined`` only: the question and the rule are ``reach1_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="reach1_terrain_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=0,
    out="results/reach1_terrain_validation_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",)},
)
