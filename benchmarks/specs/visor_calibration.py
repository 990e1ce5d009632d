"""The judge's calibration on the validation-only visored dome (``visored_dome``), wam_barrett, 6 poses: the best of 32
grasps sampled around the true object, floating and arm mode. What the dome's validation runs
(``visor_validation``) are read against."""

from benchmarks.runner import Judge, Spec

SPEC = Spec(
    name="visor_calibration",
    benchmark="harness_calibration",
    split="validation",
    robots=("wam_barrett",),
    methods=(),
    trials_per_unit=6,
    judge=Judge(target="oracle"),
    out="results/harness_calibration_sampled_visor_{robot}.json",
    options={"source": "sampled", "candidates": 32, "sample_seed": 0, "classes": ("visored_dome",)},
)
