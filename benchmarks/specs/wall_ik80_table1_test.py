"""Table 1 on the test split with ``GeometricConfig.wall_max_ik`` 80 (``wall_ik80_table3_validation``), on fresh
test scenes (offset 367), the Katana's ``geometric_refined``, beside ``wall_ik80_control_table1_test`` (40, the
commit before the change, same scenes). To be run only if the validation rule of ``wall_ik80_table3_validation``
held and a validation Table 1 trial differed from its control's. Pre-registered before the run: the robust successes
against the control's (sign test on the discordant scenes), and #23's target for the Katana (lift at 0.9 of its
ceiling).

Not run: the rule of ``wall_ik80_table3_validation`` failed on its first condition (the racks)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/wall_ik80_table1_test_{robot}_{method}_offset367.json",
)
