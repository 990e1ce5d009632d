"""The open fingers kept out of the neighbours on the straight approach, on Table 2's validation kitchen: the scenes
of ``tripod_backoff_table2_validation`` (its control), ``geometric_refined`` only. The rule is
``fingers_solid_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_solid_table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=0,
    out="results/fingers_solid_table2_validation_{robot}.json",
    options={"max_scenes": 80},
)
