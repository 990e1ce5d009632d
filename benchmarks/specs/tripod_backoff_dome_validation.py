"""``dome_validation``'s scenes with refinement's tripod back-off bounded (``GeometricConfig.tripod_backoff`` 0.005
m), ``geometric_refined`` only (the rule's rows are unchanged): the question and the rule are
``tripod_backoff_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_backoff_dome_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/tripod_backoff_dome_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",)},
)
