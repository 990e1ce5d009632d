"""The clutter round's candidate WAM model (``models/wam_barrett_clutter1.json``) on the visored validation dome,
``geometric_refined`` only. The rule and the controls are ``clutter_round_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="clutter_round_visor_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/clutter_round_visor_{robot}_{method}.json",
    options={"classes": ("visored_dome",), "model": "models/wam_barrett_clutter1.json"},
)
