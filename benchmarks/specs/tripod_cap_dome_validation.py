"""``dome_validation``'s scenes and arms with the capped top for the tripod alone (``top_cap_quantile`` 0.75,
``top_cap_scope`` "tripod"): the question and the rule are ``tripod_cap_table1_validation``'s."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="tripod_cap_dome_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    out="results/tripod_cap_dome_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",)},
    comparison=Comparison(
        question="With the tripod's capped top, does refinement hold the validation dome more or less often "
        "than the rule?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
