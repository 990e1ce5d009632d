"""Does geometric's lift test (section and side grasps whose contacts cannot carry the object up are dropped:
`GeometricConfig.lift_test`, `grasp_opt.methods.section_grasps.lift_capacity`) with the side family as its fallback
(`GeometricConfig.side` "fallback": level and tilted approaches where no top-down grasp is left) plan at least as
well as geometric without them? Table 1 on the validation split, `geometric_refined` (the default method), the
scenes of `wam_shipped_validation` and `katana_shipped_validation` (offset 5000, 6 poses each; the shipped models).
The pre-registered question, per robot, by the exact sign test on robust success scene by scene against those
control arms (the same scenes, models and code but for the change): does `geometric_refined` hold more or less
often? The change ships as the default unless it holds significantly less often on either robot (p < 0.05
against it); what it does on domes and other upward-facing contacts is then measured once on the test split."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="lift_test_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/lift_test_{robot}_{method}.json",
)
