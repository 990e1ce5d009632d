"""A pinch kept off sections its open fingertips barely clear (``GeometricConfig.pinch_width_slack`` 0.0045 m each
side beyond the 3 mm approach clearance; ``section_grasps`` ``width_slack``). On the Katana's Table 1 validation
scenes (offset 5000), the rule's pinches of seen sections at least 9 cm wide (86% of its 10.5 cm opening) lifted 1 of
16 and held none robustly, against 34 of 44 lifts for sections under 8 cm: the range noise and the mirrored back
half make a seen section narrower or wider than the object by a centimetre, and the open jaw then lands on its top or
closes with its pads steep to it. Replayed on those scenes with 0.0045 m: Katana robust 38 against 37 (1 : 0), lifts
52 against 50; the WAM (offset 10000; its tripod takes every wide section) 82 against 80 (3 : 1), lifts 95 against
92.

This spec runs the variant (the default flipped to 0.0045 in the commit that runs it) on fresh validation scenes:
Table 1 validation at seed offset 12000, both robots, beside a control run of the shipped setting on the same
scenes (``width_slack_control_table1_validation``, run at the commit before the flip); and the Katana's dishwasher
racks (``width_slack_table3_validation``, racks from offset 100, with its control). Pre-registered before either
ran: 0.0045 replaces 0 as the default if (1) the Katana's Table 1 validation gains more robust successes than it
loses; (2) the WAM's Table 1 validation loses no more robust successes than it gains; (3) the racks unload no fewer
items than the control's."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="width_slack_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=12000,
    out="results/width_slack_{robot}_{method}.json",
    options={"model": None},
)
