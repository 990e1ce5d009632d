"""The target's raw points each moved along its own pixel's ray to the median depth of the target mask's own pixels in a
9 x 9 window (``GeometricConfig.masked_median_px`` 9; ``grasp_opt.perception.cloud.masked_median_points``) for a
hand without a tripod (``masked_median_scope`` "pinch": the Katana's parallel jaw), except where the raw points are
open at the top (``open_top``: a bowl, a cup), whose thin wall a median window wider than it would erase. The range
noise (2 cm) lifts a seen top 2 cm and widens a seen section by 1-2 cm; the Katana's jaw, open 10.5 cm on objects of
6-9 cm, then closes on a block's top edges or across its corners.

Dev replays on used validation scenes (Table 1 validation, ``geometric_refined``):
- Katana, offset 5000, against 38 robust of 114 (lifts 52) with the raw points: the plain masked median with windows
  of 5, 7, 9 and 13 pixels held 36, 42, 43 and 36 (lifts 52, 52, 54, 46); at 9 with the open-top exemption 45
  (13 : 6 discordant; lifts 56). Noise-free depth on the same scenes held 45, a 5 mm noise 47, the ideal grasps 58.
- WAM, offset 10000, at 9 with the exemption for every hand: 77 against 82 (5 : 10; lifts 89 against 95). Its rule's
  first grasps on the oranges moved by under 3 mm, and its tripod already reads the capped heights
  (``top_cap_scope``), so the scope keeps the WAM on its raw points: its trials are the shipped ones by construction.

This spec runs the variant (the default flipped to 9 in the commit that runs it) on fresh validation scenes beside
control runs of the shipped setting (None) at the commit before the flip, same scenes: the Katana's Table 1
validation at seed offset 13000 (``masked_median_control_table1_validation``) and its dishwasher racks from offset
110 (``masked_median_table3_validation``). Pre-registered before either ran: 9 replaces None as the default if (1)
the Katana's Table 1 validation gains more robust successes than it loses; (2) the racks unload no fewer items than
the control's."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=13000,
    out="results/masked_median_{robot}_{method}.json",
    options={"model": None},
)
