"""The WAM's refined steps re-checked by the rule, asked again where the first question pointed:
``GeometricConfig.rule_recheck_scope`` "all" (shipped "pinch": the hands without a tripod table, i.e. the Katana).
The WAM's refined rows are then taken only where the rule's approach sweep and closure on its own completion still
pass at the moved hand; otherwise half and a quarter of the step are tried, else the rule's grasp is kept.

Why: the first question (``rule_recheck_all_table1_validation``, fresh validation scenes) failed its rule on Table 1
(robust 77 against 77, 2 : 2) while its kitchen (``rule_recheck_all_table2_validation_900``) gained robust 36
against 30 of 56 (6 : 0), lifts 40 against 35. In clutter a refined step that leaves the rule's checks moves the hand
towards a neighbour or off the target's seen surface.

This spec runs the variant (the default flipped in the commit that runs it) on fresh validation scenes beside
controls of the shipped setting at the commit before the flip (``rule_recheck_all2_control_*``, same scenes): Table 1
validation (WAM, offset 19000), the two kitchens (``rule_recheck_all2_table2_validation_1000``,
``rule_recheck_all2_kitchen_meshes_validation_1000``), the terrain (``rule_recheck_all2_terrain_validation_700``) and
the two domes (``rule_recheck_all2_dome_validation_600``, ``rule_recheck_all2_visor_validation_600``).
Pre-registered before any ran: "all" replaces "pinch" as the default if (1) the two kitchens together gain more robust
successes than they lose, (2) Table 1 validation loses no more robust successes than it gains, and (3) the terrain and
the two domes together lose no more than they gain. Then, and only then, ``rule_recheck_all2_table1_test`` and
``rule_recheck_all2_table2_test`` run.

Measured: condition (1) failed (kitchens robust 48 against 48, 3 : 3), so the runs of Table 1 and the domes were
stopped unfinished and the test specs never ran (their offsets stay unused)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all2_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=19000,
    out="results/rule_recheck_all2_{robot}_{method}.json",
    options={"model": None},
)
