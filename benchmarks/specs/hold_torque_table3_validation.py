"""An ablation of the judge, not a setting of the planner: the Katana's validation racks of
``mirror_cap_control_table3_validation`` (offset 170, racks 2070170-2070179, ``geometric``, the shipped code) with
the fingers holding with the stall after closing (option ``hold`` "torque", ``sim.trial.TrialConfig.hold``) instead
of where they stopped (hand.json's ``drive.hold`` "position"), everything else the same. Racks diverge after their
first round, so only the totals compare. Nothing is chosen on it: changing the Katana's hold is a change to the
judge."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="hold_torque_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=170,
    out="results/hold_torque_table3_validation_{robot}_{method}_offset170.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0, "hold": "torque"},
)
