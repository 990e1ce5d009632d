"""The clutter round's candidate WAM model (``models/wam_barrett_clutter1.json``) on the
fresh validation kitchen (offset 200),
``geometric_refined`` only. The rule and the controls are ``clutter_round_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="clutter_round_table2_validation_200",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=200,
    out="results/clutter_round_table2_validation_200_{robot}.json",
    options={"max_scenes": 80, "model": "models/wam_barrett_clutter1.json"},
)
