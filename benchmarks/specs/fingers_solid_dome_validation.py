"""The open fingers kept out of the neighbours on the straight approach, on the validation dome: the scenes of
``tripod_backoff_dome_validation`` (its control), ``geometric_refined`` only. The rule is
``fingers_solid_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_solid_dome_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/fingers_solid_dome_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",)},
)
