"""A dark target's silhouette prism read three quarters of its assumed depth back from its foot
(``GeometricConfig.dark_plane_fraction`` 0.75; 0.5 before, its centre), on fresh validation scenes whose target the
depth camera returns no depth on (option ``targets`` "dark": of 100 scenes per class from offset 23000, the training
classes and the two domes), both robots' ``geometric_refined``, beside ``dark_prism_control_table1_validation`` (the
commit before the flip, the same scenes).

Why: a target without depth is planned on the prism of its silhouette (``silhouette_prism``), whose height is where
the silhouette's top ray crosses the vertical plane at the target's centre. That ray passes over the target's far top
edge, so at the centre it is higher than the target by half the assumed depth times its slope: on used validation
scenes, a 3.4 cm block came out 6.5 cm high, a 2.1 cm plate 7.6 cm, a 8.8 cm upturned bowl 12 cm, and the hand closed
above them. Dark targets are one trial in ten to five (every procedural object takes a dark colour with probability
0.1, and a saturated blue is dark too) and failed far more than lit ones: the WAM's used validation domes lifted 2 of
8 dark trials against 21 of 22 lit (``backoff_cradle_control_dome_500``), and its used dark trials (44, from every
Table 1 validation result so far) lifted 16. Dev replays of those 44 (used scenes, not a comparison): the plane at
0.75 lifted 28 (15 gained, 3 lost), at the far side (1.0) 15; the Katana's 22 used dark trials (plates, bowls,
blocks, which it lifts rarely even lit) lifted 1-2 at every plane.

Pre-registered before either ran: ``dark_plane_fraction`` 0.75 is shipped if (1) the WAM's dark trials here gain more
robust successes than they lose against the control, and (2) the Katana's lose no more robust successes than they
gain. Lit trials are the same in both arms by construction (the prism is built only for a target of fewer than 10
points). Then the test specs run once (``dark_prism_table1_test``, dark targets of the 13 novel classes).

Measured: 52 of the 500 scenes are dark for each robot. The WAM: robust 25 against the control's 27 (9 gained, 11
lost), lifts 26 against 28 (8 : 10); the domes 14 against 11, the training classes 11 against 16. The Katana: robust
1 against 0 (1 : 0). The rule failed on its first condition: the fraction stays 0.5 and the test specs were not run.
The control lifted 28 of these 52 fresh dark trials, where the used ones of the dev replays had lifted 16 of 44."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="dark_prism_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=100,
    seed_offset=23000,
    out="results/dark_prism_table1_validation_{robot}_{method}_offset23000.json",
    options={"classes": ["plate", "bowl", "block", "upturned_bowl", "visored_dome"], "targets": "dark"},
)
