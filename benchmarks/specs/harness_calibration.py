"""The judge's calibration: for all 18 classes, 6 poses each, the best of 32 grasps sampled around the true
object, in floating and in arm mode, for both robots (no method runs, so the test-split guard does not apply)."""

from benchmarks.runner import Judge, Spec

SPEC = Spec(
    name="harness_calibration",
    benchmark="harness_calibration",
    split="test",  # the 13 novel classes are among the scenes
    robots=("wam_barrett", "katana_gripper"),
    methods=(),
    trials_per_unit=6,
    judge=Judge(target="oracle"),
    out="results/harness_calibration_sampled_{robot}.json",
    options={"source": "sampled", "candidates": 32, "sample_seed": 0},
)
