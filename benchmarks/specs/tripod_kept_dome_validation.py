"""The tripod's rows kept as the rule placed them (``GeometricConfig.refine_tripod`` off) on ``dome_validation``'s
scenes, ``geometric_refined`` only: the question and the rule are ``tripod_kept_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_kept_dome_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/tripod_kept_dome_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",)},
)
