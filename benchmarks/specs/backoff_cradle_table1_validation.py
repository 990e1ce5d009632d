"""The rows whose contacts do not cradle the body from below bounded against backing off in a refinement
(``GeometricConfig.backoff_scope`` "cradle"): the tripod's, and every section grasp whose contacts carry nothing up
without friction (``lift_capacity`` at friction 0 at most 0: a wall, a shoulder above the widest section). With
"all" (``backoff_all_table1_validation``) the domes gained 1 : 0 but Table 1 validation lost 0 : 10, every loss a
lemon or an orange: on a round body refinement backs the hand off to close nearer the equator, on a dome it backs
off up the shoulder. Contacts that cradle the body from below (outward normals facing down) are under its widest
section, where backing off moves them towards it; the others are at or above it.

This spec runs the variant (the default flipped to "cradle" in the commit that runs it) on fresh validation scenes:
the two domes at offset 500 (30 scenes each), Table 1 validation at seed offset 10000, the Katana's Table 1
validation at offset 10000, the kitchens (with and without the mesh neighbours) at offset 700 and the terrain at
offset 500; each beside a control run of the shipped setting on the same scenes (``backoff_cradle_control_*``, run
at the commit before the flip). Pre-registered before either ran: for ``geometric_refined``, "cradle" replaces
"tripod" as the default if (1) the two domes together gain more robust successes than they lose; (2) Table 1
validation, (3) the Katana's Table 1 validation and (4) the kitchens and the terrain together each lose no more
robust successes than they gain."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=10000,
    out="results/backoff_cradle_{robot}_{method}.json",
    options={"model": None},
)
