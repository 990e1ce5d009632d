"""The score's view without the neighbours (``GeometricConfig.score_without_neighbours``) on Table 2's validation
scenes (offset 100), ``geometric_refined`` only. The rule and the controls are ``alone_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="alone_table2_validation_100",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=100,
    out="results/alone_table2_validation_100_{robot}.json",
    options={"max_scenes": 80},
)
