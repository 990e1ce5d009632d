"""Does refinement do better when it leaves the tripod's rows as the rule placed them (``GeometricConfig.refine_tripod``
off; with the 5 mm back-off bound before)? With the bound, the rule alone still held more validation domes than
refinement did: the dome 17 of 20 against 14, the visored dome 17 against 14 (3 : 0 each), where the refined tripod
hands moved sideways off the body's middle or up by the 5 mm allowed.

The scenes, models and method of ``tripod_backoff_table1_validation`` (offset 5000, 6 poses each,
``geometric_refined``, wam_barrett; the Katana has no tripod), its result the control arm at the code before the
change. Pre-registered, with ``tripod_kept_dome_validation``, ``tripod_kept_visor_validation``,
``tripod_kept_table2_validation`` and ``tripod_kept_terrain_validation``, before any of them ran: it ships if (1)
``geometric_refined`` holds (robust success) at least 31 of the 40 validation domes of both kinds (28 with the bound:
``tripod_backoff_dome_validation``, ``visor_validation``); (2) these Table 1 validation trials lose no more robust
successes than they gain against the control; (3) the validation kitchen and terrain together lose no more robust
successes with ``geometric_refined`` than they gain against ``tripod_backoff_table2_validation`` and
``tripod_backoff_terrain_validation``. It is then measured once on fresh test scenes."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="tripod_kept_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/tripod_kept_{robot}_{method}.json",
)
