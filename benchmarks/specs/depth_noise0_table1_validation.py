"""An ablation of the sensor, not a setting of the planner: the Katana's Table 1 validation scenes of
``open_top_filtered_control_table1_validation`` (offset 16000, 6 poses each, the shipped code) observed by a depth
camera without range noise (``depth_noise_m`` 0; the sensor's default is 0.02 m on the z-depth), everything else the
same. Beside the control's trials and ``benchmarks.validation_ceiling``'s ideal grasps on the same scenes, it splits
the Katana's gap to the rule's grasps on the true shapes into what the range noise costs and what the single view
and the rule's choices cost. Nothing is chosen on it."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="depth_noise0_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=16000,
    out="results/depth_noise0_{robot}_{method}.json",
    options={"model": None, "depth_noise_m": 0.0},
)
