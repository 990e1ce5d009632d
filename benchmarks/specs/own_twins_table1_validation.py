"""A mask pixel whose masked-median point lies within ``target_gap`` of the completion is the target's own for the
grasp checker (``GeometricConfig.own_pixels_by_twin`` on; off before), fresh Table 1 validation scenes (offset
25001), the Katana's ``geometric_refined``, beside ``own_twins_control_table1_validation`` (the commit before the flip,
the same scenes). The WAM's completion is of raw points (no masked median), so its plans do not change and it is not
run.

Why: the grasp checker reads the denoised cloud, whose 5 x 5 median at the target's silhouette mixes in the background
behind it, so some of the target's own pixels lie 3-5 cm off it, beside it, and only points within ``target_gap``
(3 cm) of the completion leave the checker. On a dev tube lying on the table and seen end-on (a shape not in any
split), all 12 of the rule's best grasps were refused as in collision and the plan fell back to the paper's sampler;
with the target's mask points left out, or a 5 cm gap, the rule's grasp stood.

Pre-registered before either ran: ``own_pixels_by_twin`` is shipped on if (1) the Katana's Table 1 validation here
gains more robust successes than it loses against the control, and (2) its fresh validation racks
(``own_twins_table3_validation``, 10 from offset 180, ``geometric``) unload no fewer items than the control's. Then the
test spec runs once (``own_twins_table1_test``).

Measured: 5 of the 114 plans changed. Robust 40 against the control's 40 (1 gained, a lemon; 1 lost, a potted meat
can that lifted and dropped at the shake), lifts 54 against 53 (1 : 0). The rule asked for more gained than lost and
failed on its first condition: the option stays off, and the racks and the test were not run."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="own_twins_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=25001,
    out="results/own_twins_table1_validation_{robot}_{method}_offset25001.json",
    options={"model": None},
)
