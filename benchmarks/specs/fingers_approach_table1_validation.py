"""Does ``geometric`` do better when the open fingers are kept out of the neighbours on the straight approach
(``GeometricConfig.fingers_clear_on_approach``)? Replayed on the validation kitchen and terrain, the trials that
failed with the approach guard tripped (7 of 13 terrain failures, 6 of 16 kitchen failures) had a distal finger link
pressing 16-270 N on a neighbour, the table or the target's own rim 1-24% of the approach short of the grasp, so the
hand closed on nothing. Until now no finger was checked on the approach: the straight approach's checker holds the
non-finger links only. With the option the planner checks every link, fingers included, from the pre-grasp to the
grasp against the rule's grasp checker's octree (the cloud less the target's own points within ``target_gap``).

The scenes, models and method of ``tripod_cap_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``, both robots); the controls are ``tripod_backoff_table1_validation`` (wam_barrett) and
``tripod_cap_table1_validation`` (katana_gripper, whose plans have not changed since). Pre-registered, with
``fingers_approach_table2_validation``, ``fingers_approach_terrain_validation``, ``fingers_approach_dome_validation``,
``fingers_approach_visor_validation`` and ``fingers_approach_table3_validation``, before any of them ran: the option
ships on by default if (1) these Table 1 validation trials, both robots together, lose no more robust successes than
they gain against the controls; (2) the validation kitchen and terrain together lose no more robust successes with
``geometric_refined`` than they gain against ``tripod_backoff_table2_validation`` and
``tripod_backoff_terrain_validation``; (3) the validation domes of both kinds together lose no more robust successes
than they gain against ``tripod_backoff_dome_validation`` and ``visor_validation`` (``geometric_refined``); (4) the
validation racks unload no more than one item fewer than ``tripod_cap_table3_validation``. It is then measured once
on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_approach_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/fingers_approach_{robot}_{method}.json",
)
