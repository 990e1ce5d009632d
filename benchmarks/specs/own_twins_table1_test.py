"""Table 1 on the test split with ``GeometricConfig.own_pixels_by_twin`` on (``own_twins_table1_validation``), on
fresh test scenes (offset 367), the Katana's ``geometric_refined``, beside ``own_twins_control_table1_test`` (off, the
commit before the flip, the same scenes). To be run only if the validation rule held. Pre-registered before the run,
the one comparison: the robust successes against the control's (sign test on the discordant scenes); lifts beside it,
and #23's target for the Katana (lift at 0.9 of its ceiling).

Not run: the rule failed on the Table 1 validation (``own_twins_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_table1_test",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=367,
    out="results/own_twins_table1_test_{robot}_{method}_offset367.json",
)
