"""The control of ``backoff_all_visor_validation_400``: the shipped setting (``backoff_scope`` "tripod")
on the same scenes, ``geometric_refined`` only. The rule is ``backoff_all_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_all_control_visor_validation_400",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=30,
    seed_offset=400,
    out="results/backoff_all_control_visor_400_{robot}_{method}.json",
    options={"classes": ("visored_dome",), "model": None},
)
