"""The capped top for the tripod alone (``top_cap_quantile`` 0.75, ``top_cap_scope`` "tripod") in Table 2's validation
kitchen: the scenes of ``target_gap_table2_validation`` (its control arms, at the code before the change), both
methods. The rule is ``tripod_cap_table1_validation``'s."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="tripod_cap_table2_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/tripod_cap_table2_validation_{robot}.json",
    comparison=Comparison(
        question="In the validation kitchen with the tripod's capped top, does refining geometric's grasps hold more "
        "or less "
        "often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80},
)
