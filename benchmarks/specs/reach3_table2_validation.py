"""A solve's reach 3 cm (``NeighbourhoodSizes.reach_m`` 0.03) on Table 2's validation
kitchen (the scenes of ``tripod_backoff_table2_validation``, its ``geometric_refined`` arm the control),
``geometric_refined`` only: the question and the rule are ``reach3_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="reach3_table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=0,
    out="results/reach3_table2_validation_{robot}.json",
    options={"max_scenes": 80},
)
