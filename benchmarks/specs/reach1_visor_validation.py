"""A solve's reach 1 cm (``NeighbourhoodSizes.reach_m`` 0.01) on ``visor_validation``'s
scenes (the visored dome), ``geometric_refined`` only: the question and the rule are
``reach1_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="reach1_visor_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/reach1_visor_{robot}_{method}.json",
    options={"classes": ("visored_dome",)},
)
