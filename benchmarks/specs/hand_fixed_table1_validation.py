"""Does refinement lift more in the kitchen, without losing Table 1, when its solves keep the hand's pre-shape
(``RefineOptions.hand`` "fixed": the arm alone moves the hand; the rule's fitted or tripod spread and finger curls
stay as the rule set them)? In the validation kitchens refinement lifts less than the rule and than a random step
of its length (``kitchen_control_validation_200``); a bowl grasp of the rule failed after its spread alone moved 2.6
degrees. Replayed on the 90 kitchens of ``table2_validation_100`` and ``kitchen_meshes_validation_100`` before this
rule was written: ``geometric_refined`` with the hand fixed lifted 32 and 30, against 29 and 28 (the rule 35 and 34).
Those scenes chose the question and are not part of the rule.

``geometric_refined`` on the scenes of ``fingers_solid_table1_validation`` (both robots; its results the control).
Pre-registered, with ``hand_fixed_table2_validation_200``, ``hand_fixed_kitchen_meshes_validation_200``,
``hand_fixed_terrain_validation``, ``hand_fixed_dome_validation`` and ``hand_fixed_visor_validation``, before any of
them ran: "fixed" ships as the default if (1) the two fresh kitchens of offset 200 together gain more lifts than they
lose against the ``geometric_refined`` arms of ``kitchen_control_validation_200`` and
``kitchen_meshes_control_validation_200``, and lose no more robust successes than they gain; (2) these Table 1
validation trials, both robots together, lose no more robust successes than they gain; (3) the validation terrain
(against ``fingers_solid_terrain_validation``) and (4) the two domes together (against ``fingers_solid_dome_*`` and
``fingers_solid_visor_*``) each lose no more robust successes than they gain."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="hand_fixed_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/hand_fixed_{robot}_{method}.json",
)
