"""Table 1's validation split on the validation-only visored dome (``sim.objects`` class ``visored_dome``: a dome
18-24 cm wide, 0.8-1.0 as tall as its radius, with a flat peak 10-15 cm wide sticking out 4-7 cm at 2-4.5 cm above
the table), 20 poses, wam_barrett, the shipped method and the rule alone on the same scenes: the yardstick for a
dome whose footprint and sections a brim breaks, before any grasp of it is chosen. The harness's own best-case
grasps on these shapes are ``visor_calibration``."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="visor_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    out="results/visor_validation_{robot}_{method}.json",
    options={"classes": ("visored_dome",)},
    comparison=Comparison(
        question="On the validation visored dome, does refinement hold (robust success) more often than the rule "
        "alone?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
