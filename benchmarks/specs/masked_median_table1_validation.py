"""The target's raw points each moved along its own pixel's ray to the median depth of the target mask's own pixels in a
9 x 9 window (``GeometricConfig.masked_median_px`` 9; ``grasp_opt.perception.cloud.masked_median_points``), except
where the raw points are open at the top (``open_top``: a bowl, a cup), whose thin wall a median window wider than it
would erase. The range noise (2 cm) lifts a seen top 2 cm and widens a seen section by 1-2 cm; a Katana pinch of a
block then closes on its top edges or across its corners. Dev replays on used validation scenes (Katana Table 1
validation offset 5000, control 38 robust of 114): the plain masked median with windows of 5, 7, 9 and 13 pixels held
36, 42, 43 and 36 (lifts 52, 52, 54, 46 against 52); with the open-top exemption at 9, see the CHANGELOG. Noise-free
depth on the same scenes held 45, a 5 mm noise 47, the ideal grasps 58.

This spec runs the variant (the default flipped to 9 in the commit that runs it) on fresh validation scenes beside
control runs of the shipped setting (None) at the commit before the flip, same scenes: Table 1 validation at seed
offset 13000, both robots (``masked_median_control_table1_validation``); the Katana's dishwasher racks from offset
110 (``masked_median_table3_validation``); the WAM's validation kitchen from offset 900 and terrain from offset 700
(``masked_median_table2_validation_900``, ``masked_median_terrain_validation_700``). Pre-registered before any of them
ran: 9 replaces None as the default if (1) the Katana's Table 1 validation gains more robust successes than it loses;
(2) the WAM's Table 1 validation loses no more robust successes than it gains; (3) the racks unload no fewer items
than the control's; (4) the WAM's kitchen and terrain together lose no more robust successes than they gain."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=13000,
    out="results/masked_median_{robot}_{method}.json",
    options={"model": None},
)
