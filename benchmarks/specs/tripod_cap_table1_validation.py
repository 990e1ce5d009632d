"""Does the section rule do better with the capped top for its tripod alone (``GeometricConfig.top_cap_quantile``
0.75 with ``top_cap_scope`` "tripod", the new defaults; off before)? The capped top for every grasp
(``top_cap_table1_validation``) held the validation dome 18 of 20 times with ``geometric`` but flattened the
validation terrain's bowl rims and block edges, so it stayed off; the tripod encloses wide sections from above, where
the noise over the top holds the palm up, and the pinches of rims, edges and narrow sections keep the seen heights.

The scenes, models and method of ``target_gap_table1_validation`` (offset 5000, 6 poses each, ``geometric_refined``),
its result being the control arm at the code before the change. Pre-registered, with
``tripod_cap_dome_validation``, ``tripod_cap_table2_validation``, ``tripod_cap_terrain_validation`` and
``tripod_cap_table3_validation``, before any of them ran: the change ships if (1) the validation dome holds (robust
success) more often with ``geometric_refined`` than in ``dome_validation`` (8 of 20); (2) these Table 1 validation
trials hold no less often on either robot (no more robust losses than wins against the control); (3) the validation
kitchen and terrain together lose no more robust successes with ``geometric_refined`` than they gain against
``target_gap_table2_validation`` and ``table2_terrain_validation``; (4) the validation racks unload no more than one
item fewer than ``target_gap_table3_validation``. It is then measured once on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_cap_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/tripod_cap_{robot}_{method}.json",
)
