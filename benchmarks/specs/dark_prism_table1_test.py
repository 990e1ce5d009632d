"""Table 1 on the test split with ``GeometricConfig.dark_plane_fraction`` 0.75 (``dark_prism_table1_validation``),
on fresh test scenes whose target the depth camera returns no depth on (option ``targets`` "dark": of 60 scenes per
novel class from offset 367), both robots' ``geometric_refined``, beside ``dark_prism_control_table1_test`` (0.5, the
commit before the flip, the same scenes). To be run only if the validation rule held.

Pre-registered before the run, the one comparison: the WAM's robust successes on these dark trials against the
control's (sign test on the discordant trials); lifts reported beside it, and the Katana's the same way. Lit trials
do not change, so the change's effect on a whole Table 1 run is this one's times the share of dark trials.

Not run: the validation rule failed (``dark_prism_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="dark_prism_table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=60,
    seed_offset=367,
    out="results/dark_prism_table1_test_{robot}_{method}_offset367.json",
    options={"targets": "dark"},
)
