"""The control of ``dark_prism_table1_test``: ``GeometricConfig.dark_plane_fraction`` 0.5, at the commit before the
flip, the same fresh dark test scenes (of 60 per novel class from offset 367), both robots' ``geometric_refined``.
The comparison is pre-registered in ``dark_prism_table1_test``.

Not run: the validation rule failed (``dark_prism_table1_validation``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="dark_prism_control_table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=60,
    seed_offset=367,
    out="results/dark_prism_control_table1_test_{robot}_{method}_offset367.json",
    options={"targets": "dark"},
)
