"""A thin target's wall pinches tried with IK up to 80 of them (``GeometricConfig.wall_max_ik`` 80; 40 before), the
Katana's validation dishwasher racks from offset 160 (racks 2070160-2070169, ``geometric``), beside
``wall_ik80_control_table3_validation`` (the commit before the change, same racks).

Why: the wall pinches are placed in IK each approach line's best first (``by_direction``) and only the first
``wall_max_ik`` are tried; on a plate standing in a rack the reachable ones can lie past the first 40. Dev replay on
used validation racks (offset 150, not a comparison): 16 items against 13, the whole gain one rack (2070150).

Pre-registered before either ran (the change costs IK time on every thin target, so it must gain, not only not
lose): 80 replaces 40 as the default if (1) these racks unload more items than the control's, (2) the Katana's
Table 1 validation (``wall_ik80_table1_validation``, offset 22000) gains at least as many robust successes as it
loses against its control, and (3) ``benchmarks.geometric_speed`` (validation split, both robots, default scenes)
run back to back at the two commits on one machine gives each robot's and group's plan p90 at most 1.1 times the
control's; where it shows a WAM plan that differs (``compare``'s theta check), the WAM's Table 1 validation (offset
22000) is run too and must gain at least as many robust successes as it loses. Then, and only then, the test specs
run (``wall_ik80_table3_test``; ``wall_ik80_table1_test`` where a validation Table 1 trial differed).

Measured: 10 items against the control's 10 (plates 10 of 33 attempts against 10 of 33, bowls 0 of 18 against 0 of
18). Nine racks ran attempt for attempt the same; on the tenth (2070166) the order of the attempts differed and
neither unloaded an item. The rule failed on its first condition: the default stays 40, and the Table 1 validation,
``geometric_speed`` and test specs were not run (the two Table 1 runs were stopped part-way once the racks had
decided; their partial logs were not kept)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wall_ik80_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=160,
    out="results/wall_ik80_table3_validation_{robot}_{method}_offset160.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
