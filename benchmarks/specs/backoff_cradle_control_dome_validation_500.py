"""The control of ``backoff_cradle_dome_validation_500``: the shipped setting (``backoff_scope`` "tripod")
on the same scenes, ``geometric_refined`` only. The rule is ``backoff_cradle_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_control_dome_validation_500",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=30,
    seed_offset=500,
    out="results/backoff_cradle_control_dome_500_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",), "model": None},
)
