"""Table 3 on the test split with ``GeometricConfig.half_turn_twins`` on (``half_turn_table3_validation``), on racks no
earlier Table 3 test run used (offset 136: racks 70136-70145), the Katana's ``geometric`` unloading 10 racks (at most 8
rounds each), the target found by the planner's segmenter, beside ``half_turn_control_table3_test`` (off, the commit
before the flip, same racks). To be run only if the validation rule of ``half_turn_table3_validation`` held.
Pre-registered before the run: items unloaded against the control's, and #23's targets (plates at least 85%, bowls
75%, mugs 60% of attempts)."""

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
