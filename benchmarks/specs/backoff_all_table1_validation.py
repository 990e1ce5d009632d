"""Every row of the rule bounded against backing off in a refinement (``GeometricConfig.backoff_scope`` "all"), not
only the tripod's. On the validation domes, every step of ``geometric_refined`` that lost a grasp the rule alone
held raised the hand 13-19 mm (replays of the 80 dome scenes at offsets 100 and 200, ground truth for diagnosis
only: 8 steps rose more than 10 mm, none held robustly, and the rule's grasp held in 7 of them): the fingers then
close higher up the dome's shoulder. ``tripod_backoff`` (5 mm) bounds that rise for the tripod's rows only; the rows
that rose were the other enclosures.

This spec runs the variant (the default flipped to "all" in the commit that runs it) on fresh validation scenes:
Table 1 validation at seed offset 9000, the two domes at offset 400 (30 scenes each), the kitchens (with and
without the mesh neighbours) at offset 600 and the terrain at offset 400, each beside a control run of the shipped
setting on the same scenes (``backoff_all_control_*``, run at the commit before the flip). Pre-registered before
either ran: for ``geometric_refined``, "all" replaces "tripod" as the default if (1) the two domes together gain
more robust successes than they lose; (2) Table 1 validation loses no more robust successes than it gains; (3) the
kitchens and the terrain together lose no more robust successes than they gain; (4), added before any run had
ended, the Katana's Table 1 validation (``backoff_all_katana_table1_validation``, whose rows "all" bounds where
"tripod" bounded none) loses no more robust successes than it gains."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_all_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=9000,
    out="results/backoff_all_{robot}_{method}.json",
    options={"model": None},
)
