"""``GeometricConfig.top_cap_quantile`` 0.75 in Table 2's validation kitchen: the scenes of
``target_gap_table2_validation`` (its control arms, at the code before the change), both methods. Pre-registered
beside ``top_cap_table1_validation`` (written before any clutter or rack run of the cap): the cap stays the default
only if, here and on the validation terrain (``top_cap_terrain_validation``) together, ``geometric_refined`` loses no
more robust successes against its control than it gains, and the validation racks (``top_cap_table3_validation``)
unload no more than one item fewer than theirs."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="top_cap_table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/top_cap_table2_validation_{robot}.json",
    comparison=Comparison(
        question="In the validation kitchen with the capped top, does refining geometric's grasps hold more or less "
        "often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
