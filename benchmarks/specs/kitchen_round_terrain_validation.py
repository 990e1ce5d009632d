"""The kitchen round's candidate WAM model (``models/wam_barrett_kitchen1.json``) on the
validation terrain,
``geometric_refined`` only. The rule and the controls are ``kitchen_round_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="kitchen_round_terrain_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=0,
    out="results/kitchen_round_terrain_validation_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",), "model": "models/wam_barrett_kitchen1.json"},
)
