"""The Katana's pinches turned towards the faces of its completed target: ``GeometricConfig.pinch_face_weight`` 0.05
(score per rad by which a pinch's closing axis turns from the nearest horizontal principal axis of the completed
target's points, for a hand without a tripod table; 0 before, and for the WAM always).

Why: on the Katana's validation blocks the rule closed 20-28 degrees off a block's face where a direction within
2 degrees of it scored within 2 mm of torque arm (noise), and the single pad met the block's top edge. Dev replays
(used validation scenes, ``geometric_refined``, robust): offset 6000, 40 against 32 (9 : 2); offset 5000, 40
against 44 of 111 (3 : 7), but offset 5000 chose the shipped ``masked_median_px``, so the shipped code is its best
of ten variants there (the CHANGELOG).

This spec runs the variant (the default flipped to 0.05 in the commit that runs it) on fresh validation scenes
beside control runs of the shipped setting (0) at the commit before the flip, same scenes: the Katana's Table 1
validation at seed offset 15000 (``face_weight_control_table1_validation``) and its dishwasher racks from offset 130
(``face_weight_table3_validation``, ``face_weight_control_table3_validation``). Pre-registered before either ran:
0.05 replaces 0 as the default if (1) the Katana's Table 1 validation gains more robust successes than it loses;
(2) the racks unload no fewer items than the control's. Then, and only then, ``face_weight_table1_test`` runs."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_weight_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=15000,
    out="results/face_weight_{robot}_{method}.json",
    options={"model": None},
)
