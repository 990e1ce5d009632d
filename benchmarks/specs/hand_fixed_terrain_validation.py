"""The hand's pre-shape kept by refinement (``RefineOptions.hand`` "fixed") on the validation terrain,
``geometric_refined`` only. The rule and the controls are ``hand_fixed_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="hand_fixed_terrain_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=0,
    out="results/hand_fixed_terrain_validation_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",)},
)
