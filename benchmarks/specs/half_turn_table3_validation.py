"""A parallel gripper's rule grasps placed as their half-turn twins where IK does not reach them as given
(``GeometricConfig.half_turn_twins`` on; off before), the Katana's validation dishwasher racks from offset 150
(``geometric``), beside ``half_turn_control_table3_validation`` (the commit before the flip, same racks).

Why: the Katana's wrist roll covers -171.5 to 164.5 degrees, so a pinch that asks a roll in the 24-degree gap is not
reached as the rule oriented it, though the same pinch turned half a turn about its approach is (the gripper's fingers
are mirrored: ``hand.json`` ``half_turn_symmetric``). On the used validation racks (offset 140) two of five failed
plates had no reachable rule grasp for this reason alone. Dev replay there: 16 items against 16, plates 12 of 26
attempts against 12 of 28.

Pre-registered before either ran, a non-inferiority rule (the change removes a defect: the planner never asked IK
for a pose the arm reaches that is the same grasp): ``half_turn_twins`` on replaces off as the default if (1) these
racks unload at least as many items as the control's and (2) the Katana's Table 1 validation
(``half_turn_table1_validation``, offset 21000) gains at least as many robust successes as it loses against its
control. Then, and only then, the test specs run (``half_turn_table3_test``, ``half_turn_table1_test``).

Measured: 13 items against the control's 10 (plates 10 of 25 attempts against 9 of 22, bowls 3 of 14 against 1 of 12).
The whole gain is one rack (2070153): the control found no plan for any of its items, the variant unloaded 3; the other
nine racks unloaded the same. Table 1: every one of the 114 trials the same (robust 43, lifts 57). The rule held: the
default is on, and the test specs ran."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=150,
    out="results/half_turn_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
