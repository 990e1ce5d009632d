"""A parallel jaw's pinches turned towards the sides of the least-area rectangle round the seen points' footprint
(``GeometricConfig.pinch_face_axes`` "seen_rectangle"; "completed" before, the completed target's horizontal
principal axes), fresh Table 1 validation scenes (offset 24001), the Katana's ``geometric_refined``, beside
``face_rect_control_table1_validation`` (the commit before the flip, the same scenes). The WAM's hand has a tripod
table, whose plans the face weight does not touch, so it is not run.

Why: the camera looks along a world axis, and the visibility mirror completes a target about a vertical plane across
that view, so the completion's principal axes turn towards the view. On used validation scenes (offset 22001,
a diagnosis, not a comparison) the completion's axes missed procedural blocks' sides by 0.9-22 degrees (two of six
by 17 and 22), the rectangle round the seen points by 0.4-1.8; the wood block's by 6-44 against 0.4-7.5. The
Katana's pinches then closed across a box's corner: on the gelatin boxes (2 of 6 lifted; its ideal grasps on the
true shape, 6 of 6) the pads met the box's top edges with normals 25-40 degrees below level. A dev replay of those
used scenes (114 trials) gained 2 robust successes (a block, a gelatin box) and lost none.

Pre-registered before either ran: "seen_rectangle" is shipped if (1) the Katana's Table 1 validation here gains more
robust successes than it loses against the control, and (2) its fresh validation racks
(``face_rect_table3_validation``, 10 from offset 180, ``geometric``) unload no fewer items than the control's. Then
the test spec runs once (``face_rect_table1_test``).

Measured: robust 37 against the control's 41 (0 gained, 4 lost: a gelatin box, the scissors, two hammers), lifts 52
against 56 (0 : 4). The rule failed on its first condition: the axes stay "completed", and the racks and the test
were not run. On a hammer or scissors the rectangle round the seen points is not a box's faces, and the face weight
then turned the pinch off the handle."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="face_rect_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=24001,
    out="results/face_rect_table1_validation_{robot}_{method}_offset24001.json",
    options={"model": None},
)
