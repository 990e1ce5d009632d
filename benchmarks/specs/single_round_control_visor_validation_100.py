"""The control of ``single_round_visor_validation_100``: the shipped WAM model on the same scenes,
``geometric_refined`` only. The rule is ``single_round_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round_control_visor_validation_100",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=100,
    out="results/single_round_control_visor_100_{robot}_{method}.json",
    options={"classes": ("visored_dome",), "model": None},
)
