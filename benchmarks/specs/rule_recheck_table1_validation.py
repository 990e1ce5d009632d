"""Refinement's steps of the Katana's rows re-checked by the rule at the moved pose: ``GeometricConfig``
``rule_closure_required`` on with ``rule_recheck_scope`` "pinch" (the hands without a tripod table; off before). A
step of ``geometric_refined`` is then taken only where the rule's approach sweep and closure on its own completion
still pass at the moved hand (:func:`~grasp_opt.methods.section_grasps.recheck_at`: every finger reaches the object
before the support, the open fingers clear it on the way down, contacts on both sides); otherwise half and a quarter
of it are tried, else the rule's grasp is kept.

Why: the Katana's jaw forgives little. Its ideal grasps on the true shapes of the validation scenes (offset 16000,
``results/grasp_tolerance_katana_gripper_offset16000.json``) hold at 5 mm off along the closing axis (95%) but 55-60%
at 10 mm, and 70-80% at 5 mm up; refinement moves the Katana's hand 0.7-2 cm (the softball, validation offset 16000:
1.3 cm towards the camera and up to 7 mm up, 3 robust of 6 unrefined, 0 refined; a 10 cm block without range noise,
2 cm along the closing axis onto its edge). Dev replay (used validation scenes, offset 16000, the shipped code as the
control): robust 4 : 0 over the first 80 trials, the same with a torque-arm slack of 5 mm as well. The WAM (its hand
has a tripod table) and the dishwasher racks (Table 3 runs ``geometric``, unrefined) do not change, so they are not
run.

This spec runs the variant (the default flipped in the commit that runs it) on fresh validation scenes (Table 1
validation, seed offset 17000) beside a control run of the shipped setting at the commit before the flip, same scenes
(``rule_recheck_control_table1_validation``). Pre-registered before either ran: on replaces off as the default if the
Katana's Table 1 validation gains more robust successes than it loses. Then, and only then,
``rule_recheck_table1_test`` runs."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rule_recheck_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=17000,
    out="results/rule_recheck_{robot}_{method}.json",
    options={"model": None},
)
