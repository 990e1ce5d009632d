"""Does the grasp checker see the target's neighbours better with ``GeometricConfig.target_gap_shape`` "surface"
(cloud points within 3 cm of the completed target's points, in 3-D, leave the checker) than with "column" (those
within 3 cm of its footprint, at any height: a rack's tines and the next plate 2-3 cm away are left out with it)?
The dishwasher's 10 validation racks of ``table3_lift_validation`` (its control arm: the same racks, mount and
code but for the change). Pre-registered, with the two specs beside it (``target_gap_table1_validation``,
``target_gap_table2_validation``): "surface" becomes the default if it unloads at least as many items on these
racks as the control, the Table 1 validation trials hold no less often on either robot (exact sign test on robust
success, p < 0.05 against it) and the validation kitchen lifts no fewer targets with ``geometric_refined``; it is then
measured once on the test racks and the test kitchen."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="target_gap_table3_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/target_gap_table3_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.0},
)
