"""The control of ``single_round2_terrain_validation_300``: the shipped WAM model on the same scenes,
``geometric_refined`` only. The rule is ``single_round2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round2_control_terrain_validation_300",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=300,
    out="results/single_round2_control_terrain_validation_300_{robot}.json",
    options={"max_scenes": 80, "kinds": ("clutter_terrain",), "model": None},
)
