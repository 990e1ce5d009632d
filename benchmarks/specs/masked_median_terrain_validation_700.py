"""The terrain of ``masked_median_table1_validation``'s pre-registered rule (its docstring)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median_terrain_validation_700",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=700,
    out="results/masked_median_terrain_validation_700_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",), "model": None},
)
