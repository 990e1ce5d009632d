"""The kitchens of ``masked_median_table1_validation``'s pre-registered rule (its docstring)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median_control_table2_validation_900",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=900,
    out="results/masked_median_control_table2_validation_900_{robot}.json",
    options={"max_scenes": 80, "model": None},
)
