"""Does refinement do better when it may back the tripod's hand off its approach by at most 5 mm
(``GeometricConfig.tripod_backoff`` 0.005 m; unbounded before)? On the validation dome every refined tripod grasp
that failed had its hand centre moved 1-2 cm back along the approach (the learned score rises as the fingers climb
the slope), while the rule alone held 17 of 20 domes; refinement's Table 1 validation wins over the rule (lemons,
oranges, softballs) are pinches, which stay unbounded.

The scenes, models and method of ``tripod_cap_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``), its result the control arm at the code before the change; wam_barrett only (the Katana's jaw
has no tripod, so none of its rows is bounded). Pre-registered, with ``tripod_backoff_dome_validation``,
``tripod_backoff_table2_validation`` and ``tripod_backoff_terrain_validation``, before any of them ran: the bound
ships if (1) ``geometric_refined`` holds (robust success) at least 13 of the 20 validation domes (9 in
``tripod_cap_dome_validation``); (2) these Table 1 validation trials lose no more robust successes than they gain
against the control; (3) the validation kitchen and terrain together lose no more robust successes with
``geometric_refined`` than they gain against ``tripod_cap_table2_validation`` and ``tripod_cap_terrain_validation``.
It is then measured once on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_backoff_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/tripod_backoff_{robot}_{method}.json",
)
