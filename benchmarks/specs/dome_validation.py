"""Table 1's validation split on the validation-only dome (``sim.objects`` class ``upturned_bowl``: a mixing bowl
upside down, 17-24 cm wide, 0.8-1.0 as tall as its radius), 20 poses, wam_barrett, the shipped method and the rule
alone on the same scenes. It is the yardstick for grasps of a dome (the palm over its crown, the fingers wrapping
down to its lowest band) before any of them is chosen; the harness's own best-case grasps on these shapes are
``benchmarks.harness_calibration --classes upturned_bowl``."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="dome_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    out="results/dome_validation_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",)},
    comparison=Comparison(
        question="On the validation dome, does refinement hold (robust success) more often than the rule alone?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
