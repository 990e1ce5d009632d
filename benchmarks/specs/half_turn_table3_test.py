"""Table 3 on the test split with ``GeometricConfig.half_turn_twins`` on (``half_turn_table3_validation``), on racks no
earlier Table 3 test run used (offset 136: racks 70136-70145), the Katana's ``geometric`` unloading 10 racks (at most 8
rounds each), the target found by the planner's segmenter, beside ``half_turn_control_table3_test`` (off, the commit
before the flip, same racks). To be run only if the validation rule of ``half_turn_table3_validation`` held.
Pre-registered before the run: items unloaded against the control's, and #23's targets (plates at least 85%, bowls
75%, mugs 60% of attempts).

Measured: 16 items against the control's 13 (1.6 against 1.3 per rack); plates 9 of 20 attempts (45%) against 8 of 20,
bowls 1 of 6 against 0 of 5, mugs 6 of 17 (35%) against 5 of 18. As on validation the whole gain is one rack (70140:
3 items against none); the other nine unloaded the same. #23's targets are missed (plates 45% of 85, bowls 17% of
75, mugs 35% of 60)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=136,
    out="results/half_turn_table3_test_{robot}_{method}_offset136.json",
    options={"max_rounds": 8},
)
