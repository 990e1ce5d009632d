"""The control of ``dark_prism_table1_validation``: ``GeometricConfig.dark_plane_fraction`` 0.5 (a dark target's
silhouette read at its centre), at the commit before the flip, the same fresh dark validation scenes (of 100 per
class from offset 23000, the training classes and the two domes), both robots' ``geometric_refined``. The rule is
pre-registered in ``dark_prism_table1_validation``.

Measured: 52 dark trials per robot; the WAM robust 27 (lifts 28), the Katana 0."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="dark_prism_control_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=100,
    seed_offset=23000,
    out="results/dark_prism_control_table1_validation_{robot}_{method}_offset23000.json",
    options={"classes": ["plate", "bowl", "block", "upturned_bowl", "visored_dome"], "targets": "dark"},
)
