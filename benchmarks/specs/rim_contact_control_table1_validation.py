"""The control of ``rim_contact_table1_validation``: the shipped setting (``rim_contact_depth`` None)
on the same scenes, ``geometric_refined`` only. The rule is ``rim_contact_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=11000,
    out="results/rim_contact_control_{robot}_{method}.json",
    options={"model": None},
)
