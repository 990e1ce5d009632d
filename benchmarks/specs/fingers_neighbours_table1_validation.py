"""Does ``geometric`` do better when the open fingers are kept out of the neighbours on the straight approach
(``GeometricConfig.fingers_clear_on_approach``, :func:`grasp_opt.methods.geometric.neighbour_checker`)? Replayed on
the validation kitchen and terrain, the trials that failed with the approach guard tripped (7 of 13 terrain failures,
6 of 16 kitchen failures) had a distal finger link pressing 16-270 N on a neighbour, the table or the target's own rim
1-24% of the approach short of the grasp, so the hand closed on nothing. No finger was checked on the approach: the
straight approach's checker holds the non-finger links only.

The first version (``fingers_approach_*``) checked every link against the grasp checker's octree, the table in it:
the kitchen held 16 of 45 against 26 (1 : 11, plates whose open fingertips reach down beside them into the table's
voxels), the terrain 31 against 31 (4 : 4), the first 64 Table 1 validation trials 50 against 57 (0 : 7); stopped
there. This version checks the approach a second time, every link and the fingers against the cloud less the
target's own points and less the support band (:data:`grasp_opt.perception.cloud.SUPPORT_BAND_M` above the support).

The scenes, models and method of ``tripod_cap_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``, both robots); the controls are ``tripod_backoff_table1_validation`` (wam_barrett) and
``tripod_cap_table1_validation`` (katana_gripper, whose plans have not changed since). Pre-registered, with
``fingers_neighbours_table2_validation``,
``fingers_neighbours_terrain_validation``, ``fingers_neighbours_dome_validation``,
``fingers_neighbours_visor_validation`` and ``fingers_neighbours_table3_validation``, before any of them ran: the option
ships on by default if (1) these Table 1 validation trials, both robots together, lose no more robust successes than
they gain against the controls; (2) the validation kitchen and terrain together lose no more robust successes with
``geometric_refined`` than they gain against ``tripod_backoff_table2_validation`` and
``tripod_backoff_terrain_validation``; (3) the validation domes of both kinds together lose no more robust successes
than they gain against ``tripod_backoff_dome_validation`` and ``visor_validation`` (``geometric_refined``); (4) the
validation racks unload no more than one item fewer than ``tripod_cap_table3_validation``. It is then measured once
on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_neighbours_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/fingers_neighbours_{robot}_{method}.json",
)
