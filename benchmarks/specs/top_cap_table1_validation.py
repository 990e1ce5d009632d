"""Does the section rule do better on the seen heights capped at the 75% quantile of their neighbours within 1.5 cm
(``GeometricConfig.top_cap_quantile`` 0.75, the new default; None before)? The 2 cm range noise lifts the highest
seen points of a target 3-4 cm above its true top, and the rule's hand must clear them: on the validation dome
(``dome_validation``) the rule's palm stayed 3-5 cm above the crown, where the fingers close on the dome's slope.

The scenes, models and method of ``target_gap_table1_validation`` (offset 5000, 6 poses each, ``geometric_refined``),
its result being the control arm at the code before the change. Pre-registered, with ``top_cap_dome_validation``:
the cap becomes the default if the validation dome holds (robust success) more often with ``geometric_refined``
than in ``dome_validation`` and these Table 1 validation trials hold no less often on either robot (no more robust
losses than wins against the control); it is then measured once on fresh Table 1 test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="top_cap_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/top_cap_{robot}_{method}.json",
)
