"""The capped top for the tripod alone (``top_cap_quantile`` 0.75, ``top_cap_scope`` "tripod") on Table 2's validation
terrain: the scenes of ``table2_terrain_validation`` (its control arms), both methods. The rule is
``tripod_cap_table1_validation``'s."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="tripod_cap_terrain_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/tripod_cap_terrain_validation_{robot}.json",
    comparison=Comparison(
        question="On the validation terrain with the tripod's capped top, does refining geometric's grasps hold more "
        "or less "
        "often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80, "kinds": ("clutter_terrain",)},
)
