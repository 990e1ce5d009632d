"""Table 3 on the test split with ``GeometricConfig.wall_max_ik`` 80 (``wall_ik80_table3_validation``), on racks no
earlier Table 3 test run used (offset 146: racks 70146-70155), the Katana's ``geometric`` unloading 10 racks (at most
8 rounds each), the target found by the planner's segmenter, beside ``wall_ik80_control_table3_test`` (40, the commit
before the change, same racks). To be run only if the validation rule of ``wall_ik80_table3_validation`` held.
Pre-registered before the run: items unloaded against the control's, and #23's targets (plates at least 85%, bowls
75%, mugs 60% of attempts).

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=146,
    out="results/wall_ik80_table3_test_{robot}_{method}_offset146.json",
    options={"max_rounds": 8},
)
