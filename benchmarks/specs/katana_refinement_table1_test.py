"""Table 1 on the test split for the Katana with its target depths at the median of its own mask's pixels
(``GeometricConfig.masked_median_px`` 9, shipped after ``masked_median2_table1_test``), on scenes no earlier Table 1
test run used (offset 247): the 13 novel classes, 20 poses each, ``geometric`` (the rule's grasps unrefined) and
``geometric_refined`` (the default method) on the same scenes. It replaces the Katana's ``geometric`` test row, which
was run before the masked median (offset 207).
Pre-registered before the run, the one comparison: robust success of ``geometric_refined`` against ``geometric``,
trial by trial (discordant pairs, two-sided sign test): #22's target that refinement adds at least 10 points over its
unrefined seeds on test. Beside it, the Katana's Table 1 lift against 0.9 of its ceiling (#23)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="katana_refinement_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=247,
    out="results/katana_refinement_table1_test_{robot}_{method}_offset247.json",
    comparison=Comparison(
        question="For the Katana with its depths filtered within the target mask, on fresh novel-class scenes, does "
        "refining geometric's grasps (geometric_refined) hold under the disturbance more or less often than "
        "geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
