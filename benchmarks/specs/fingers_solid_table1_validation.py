"""Does ``geometric`` do better when the open fingers are kept out of the neighbours on the straight approach
(``GeometricConfig.fingers_clear_on_approach``, :func:`grasp_opt.methods.geometric.neighbour_checker`)? Replayed on
the validation kitchen and terrain, the trials that failed with the approach guard tripped (7 of 13 terrain failures,
6 of 16 kitchen failures) had a distal finger link pressing 16-270 N on a neighbour, the table or the target's own rim
1-24% of the approach short of the grasp, so the hand closed on nothing. No finger was checked on the approach: the
straight approach's checker holds the non-finger links only.

The first version (``fingers_approach_*``) checked every link against the grasp checker's octree, the table in it:
the kitchen held 16 of 45 against 26 (1 : 11, plates whose open fingertips reach down beside them into the table's
voxels), the terrain 31 against 31 (4 : 4), the first 64 Table 1 validation trials 50 against 57 (0 : 7); stopped
there. The second (``fingers_neighbours_*``) left the support band out: Table 1 validation 84 against 89 on the
WAM (0 : 5; single objects, where its fingers met the sensor's stray and mixed pixels more than 3 cm from the
completion) and 37 against 37 on the Katana; kitchen 23 against 26 (1 : 4); terrain 35 against 31 (5 : 1); domes
28 against 28; racks 14 items against 13. Its rule failed on (1). Replayed, its terrain wins were partly rows
turned away by stray pixels, after which a later row lifted. This third version keeps as neighbours only the
points on a body of at least three of the feature index's 1 cm voxels (joined by links under 1.5 cm)
(:func:`grasp_opt.methods.geometric.neighbours_of`). It was tried on 14 of these validation trials (the second
version's Table 1 and kitchen losses and its terrain wins and losses) before this rule was written: the losses came
back, the terrain wins did not.

The scenes, models and method of ``tripod_cap_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``, both robots); the controls are ``tripod_backoff_table1_validation`` (wam_barrett) and
``tripod_cap_table1_validation`` (katana_gripper, whose plans have not changed since). Pre-registered, with
``fingers_solid_table2_validation``,
``fingers_solid_terrain_validation``, ``fingers_solid_dome_validation``,
``fingers_solid_visor_validation`` and ``fingers_solid_table3_validation``, before any of them ran: the option
ships on by default if (1) these Table 1 validation trials, both robots together, lose no more robust successes than
they gain against the controls; (2) the validation kitchen and terrain together lose no more robust successes with
``geometric_refined`` than they gain against ``tripod_backoff_table2_validation`` and
``tripod_backoff_terrain_validation``; (3) the validation domes of both kinds together lose no more robust successes
than they gain against ``tripod_backoff_dome_validation`` and ``visor_validation`` (``geometric_refined``); (4) the
validation racks unload no more than one item fewer than ``tripod_cap_table3_validation``. It is then measured once
on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_solid_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/fingers_solid_{robot}_{method}.json",
)
