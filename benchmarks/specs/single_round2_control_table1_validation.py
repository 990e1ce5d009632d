"""The control of ``single_round2_table1_validation``: the shipped WAM model on the same scenes,
``geometric_refined`` only. The rule is ``single_round2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round2_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=8000,
    out="results/single_round2_control_{robot}_{method}.json",
    options={"model": None},
)
