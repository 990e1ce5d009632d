"""The visibility mirror's plane held so that the completed target is no deeper along the view than the larger of
its seen depth along the view and its seen width across it (``GeometricConfig.mirror_depth_cap`` on; off before),
the Katana's validation dishwasher racks from offset 170 (racks 2070170-2070179, ``geometric``), beside
``mirror_cap_control_table3_validation`` (the commit before the change, same racks).

Why: on used validation racks (offset 160, the control of ``wall_ik80``; a diagnosis, not a comparison) a bowl tilted
towards the camera is seen from inside over its whole depth, and the least violated run of mirror planes reaches far
behind it where a standing neighbour occludes the view, so ``visibility_mirror``'s far end put the completion 11 cm
beyond the bowl's back (``benchmarks.completion_error``'s ``far_m`` 0.109-0.111 m in 2 of 18 bowl attempts) and the
rule closed on the imagined half, 13 cm from the bowl's centre. A mirror image of a shape seen from one side cannot
be deeper than twice what was seen from its nearest point to the plane; the cap bounds the plane at half the larger
seen extent from the nearest point.

Pre-registered before either ran (a defect removed, so a non-inferiority rule): the cap is shipped on if (1) these
racks unload at least as many items as the control's, and (2) the Katana's Table 1 validation
(``mirror_cap_table1_validation``, offset 22001, ``geometric_refined``) gains at least as many robust successes as it
loses against its control; where the WAM's completions on the Table 1 validation scenes change (checked offline on
the same scenes before the runs), the WAM's Table 1 validation (same offset) must gain at least as many robust
successes as it loses too. Then the test specs run once (``mirror_cap_table3_test``, racks from offset 146).

Measured: 14 items against the control's 14 (plates 13 of 36 attempts each, bowls 1 of 16 each); every attempt the
same but one plate's score (same outcome). The Katana's Table 1 validation: robust 44 against 46 (0 gained, 2 lost:
the softball at 2022232 and the cups at 2022246), lifts 55 against 56. The rule failed on its second condition: the
cap stays off, and the WAM's Table 1 validation and the test specs were not run. Offline before the runs (used
scenes, offset 22000, completions only): the cap changed 9 of 114 Katana and 16 of 114 WAM completions, the WAM's
mean absolute ``far_m`` on those 2.8 cm against 2.2 cm with it."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="mirror_cap_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=170,
    out="results/mirror_cap_table3_validation_{robot}_{method}_offset170.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
