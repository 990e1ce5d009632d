"""The single round's candidate WAM model (``models/wam_barrett_single1.json``), ``geometric_refined`` only, on the
scenes of ``single_round_visor_validation_100``. The rule and the controls are ``single_round_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round_visor_validation_100",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=100,
    out="results/single_round_visor_100_{robot}_{method}.json",
    options={"classes": ("visored_dome",), "model": "models/wam_barrett_single1.json"},
)
