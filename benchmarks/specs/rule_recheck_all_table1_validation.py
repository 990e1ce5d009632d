"""Refinement's steps re-checked by the rule for every hand: ``GeometricConfig.rule_recheck_scope`` "all" (shipped
"pinch": only the hands without a tripod table, i.e. the Katana). The WAM's refined rows are then taken only where the
rule's approach sweep and closure on its own completion still pass at the moved hand
(:func:`~grasp_opt.methods.section_grasps.recheck_at`); otherwise half and a quarter of the step are tried, else the
rule's grasp is kept. The Katana's plans do not change.

Why: a dev replay on used validation scenes (WAM, Table 1 validation, offset 12000, the shipped code as the control)
held 85 robust against 83 (3 : 1), lifts 97 against 95. An earlier replay in the WAM's kitchen found no gain.

This spec runs the variant (the default flipped in the commit that runs it) on fresh validation scenes (Table 1
validation, seed offset 18000, WAM) beside a control of the shipped setting at the commit before the flip
(``rule_recheck_all_control_table1_validation``), and in a fresh validation kitchen
(``rule_recheck_all_table2_validation_900``, against ``rule_recheck_all_control_table2_validation_900``).
Pre-registered before any ran: "all" replaces "pinch" as the default if the WAM's Table 1 validation gains more
robust successes than it loses and the kitchen loses no more robust successes than it gains. Then, and only then,
``rule_recheck_all_table1_test`` runs."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_all_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=18000,
    out="results/rule_recheck_all_{robot}_{method}.json",
    options={"model": None},
)
