"""Refinement's steps of the Katana's rows kept from rising: ``GeometricConfig.rule_rise_slack`` 0 (None before: not
checked). With the rule's re-check of a pinch hand's rows (``rule_recheck_scope`` "pinch"), a step of
``geometric_refined`` is then taken only where the moved hand is no higher than the rule's grasp, besides the sweep
and closure the re-check asks already; otherwise half and a quarter of it are tried, else the rule's grasp is kept.
Lower is left to the other checks.

Why: the rule puts a parallel jaw's contacts just below the widest section of what it sees; refinement raised the
Katana's hand by 4-7 mm towards the narrower part above it (validation offset 16000: three softballs, 2 of which held
robustly unrefined and none refined; a Rubik's cube 4 mm up and 1.4 cm along the closing axis, held unrefined, not
refined), while it lowered the hand 1-2 cm onto tuna cans the rule took 2 mm below their tops (held refined only).
Dev replay (used validation scenes, offset 16000, the shipped code as the control): robust 50 against 47 of 114
(4 : 1), lifts 60 against 58; a symmetric bound (up or down by at most 3 mm or 1.5 mm) lost 0 : 5 over the first 59
(the tuna cans), a rise slack of 2 mm or 5 mm 1 : 1. The WAM (its rows are not re-checked) and the dishwasher racks
(Table 3 runs ``geometric``, unrefined) do not change, so they are not run.

This spec runs the variant (the default flipped in the commit that runs it) on fresh validation scenes (Table 1
validation, seed offset 20000) beside a control run of the shipped setting at the commit before the flip, same scenes
(``rise_slack_control_table1_validation``). Pre-registered before either ran: 0 replaces None as the default if the
Katana's Table 1 validation gains more robust successes than it loses. Then, and only then, ``rise_slack_table1_test``
runs.

Measured: robust 42 against the control's 43 (0 : 1), lifts 53 against 51 (2 : 0). The rule failed, the default stays
None and the test specs never ran (offset 327 stays unused)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rise_slack_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=20000,
    out="results/rise_slack_{robot}_{method}.json",
    options={"model": None},
)
