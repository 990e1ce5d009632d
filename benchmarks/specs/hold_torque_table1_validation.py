"""An ablation of the judge, not a setting of the planner: the Katana's Table 1 validation scenes of
``mirror_cap_control_table1_validation`` (offset 22001, 6 poses each, ``geometric_refined``, the shipped code) with
the fingers holding with the stall after closing (option ``hold`` "torque", ``sim.trial.TrialConfig.hold``) instead
of where they stopped (hand.json's ``drive.hold`` "position"), everything else the same. It measures how much of the
Katana's Table 1 depends on how its drive holds, which no data sheet settles (``robots/katana_gripper/README.md``).
Nothing is chosen on it: changing the Katana's hold is a change to the judge."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="hold_torque_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=22001,
    out="results/hold_torque_table1_validation_{robot}_{method}_offset22001.json",
    options={"model": None, "hold": "torque"},
)
