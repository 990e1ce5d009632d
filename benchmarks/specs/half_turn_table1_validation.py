"""The Table 1 condition of ``half_turn_table3_validation`` (``GeometricConfig.half_turn_twins`` on): the Katana's
``geometric_refined`` on fresh Table 1 validation scenes (offset 21000), beside ``half_turn_control_table1_validation``
(the commit before the flip, same scenes). The rule is pre-registered in ``half_turn_table3_validation``: here, at
least as many robust successes gained as lost. The WAM's hand is not half-turn symmetric, so its plans do not change
and it is not run."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="half_turn_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=21000,
    out="results/half_turn_{robot}_{method}.json",
    options={"model": None},
)
