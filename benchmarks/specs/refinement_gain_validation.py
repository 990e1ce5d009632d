"""How much does refinement add to geometric's own grasps with the shipped models and today's code? Table 1 on the
validation split, `geometric` on the scenes of `lift_test_validation` (offset 5000, 6 poses each), whose
`geometric_refined` arm (the same code, models and scenes) it is paired with. Pre-registered before the run, per
robot: #22's target, refinement adding at least 10 points of robust success over its unrefined seeds on validation,
by the exact sign test on the scenes where the two differ (p < 0.05)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="refinement_gain_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/refinement_gain_{robot}_{method}.json",
)
