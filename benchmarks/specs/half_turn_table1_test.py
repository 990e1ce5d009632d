"""Table 1 on the test split with ``GeometricConfig.half_turn_twins`` on (``half_turn_table1_validation``), on fresh
test scenes (offset 347), the Katana's ``geometric_refined``, beside ``half_turn_control_table1_test`` (off, the commit
before the flip, same scenes). To be run only if the validation rule of ``half_turn_table3_validation`` held.
Pre-registered before the run: the robust successes against the control's (sign test on the discordant scenes), and
#23's target for the Katana (lift at 0.9 of its ceiling).

Measured: every one of the 260 trials the same as the control's (robust 97, 37.3%; lifts 103, 39.6%). The Katana's
lift is 0.67 of its 59% ceiling (#23 asks 0.9)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=347,
    out="results/half_turn_table1_test_{robot}_{method}_offset347.json",
)
