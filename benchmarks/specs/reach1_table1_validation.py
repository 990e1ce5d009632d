"""Does refinement do better when a solve may move the hand centre only 1 cm from its seed
(``NeighbourhoodSizes.reach_m`` 0.01; 0.02 before)? With 3 cm (``reach3_table1_validation``) refinement did worse on
every validation set but the domes (Table 1 WAM 83 against 89 robust, kitchen 20 against 26, terrain 27 against 31):
its longer moves took more grasps off. A shorter reach moves less.

The scenes, models and method of ``tripod_backoff_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``) for wam_barrett, and of ``tripod_cap_table1_validation`` for katana_gripper (its code unchanged
since), their results the control arms at the code before the change. Pre-registered, with
``reach1_dome_validation``, ``reach1_visor_validation``, ``reach1_table2_validation`` and
``reach1_terrain_validation``, before any of them ran: the reach ships if (1) on each robot these Table 1
validation trials gain more robust successes than they lose against the control; (2) the two validation domes
together hold at least as many (28 of 40: ``tripod_backoff_dome_validation``, ``visor_validation``); (3) the
validation kitchen and terrain together lose no more robust successes than they gain against
``tripod_backoff_table2_validation`` and ``tripod_backoff_terrain_validation``. It is then measured once on fresh
test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="reach1_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/reach1_{robot}_{method}.json",
)
