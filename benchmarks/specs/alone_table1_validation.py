"""Does refinement do better in clutter when the learned score it climbs reads the cloud less the target's
neighbours (``GeometricConfig.score_without_neighbours``; ``PlanContext.score_index``)? The score was trained on one
object on a table (the datasets' ``single`` scenes); in the kitchen refinement lifts less than the rule alone, on test
three times and on validation (``table2_validation_100``: 35 against 29, 8 : 2; with mesh neighbours 6 : 1 and 9 :
3). With the option, refinement scores its seed and every step on a feature index of the denoised cloud less the
points of the target's neighbours (``neighbours_of``); the exact checks still read the whole cloud. Replayed on 10
trials of ``table2_validation_100`` before this rule was written: 2 of its 8 losses came back, its 2 wins stayed.

``geometric_refined`` on the scenes of ``fingers_solid_table1_validation`` (both robots; its results the control).
Pre-registered, with ``alone_table2_validation``, ``alone_table2_validation_100``, ``alone_kitchen_meshes_validation``,
``alone_kitchen_meshes_validation_100`` and ``alone_terrain_validation``, before any of them ran: the option ships on
by default if (1) the four kitchens together gain more lifts than they lose against their controls
(``fingers_solid_table2_validation``, ``table2_validation_100``, ``kitchen_meshes_validation``,
``kitchen_meshes_validation_100``, their ``geometric_refined`` arms) and lose no more robust successes than they
gain; (2) these Table 1 validation trials, both robots together, lose no more robust successes than they gain; (3)
the validation terrain loses no more robust successes than it gains against ``fingers_solid_terrain_validation``.
The domes (single objects, as Table 1's) are not rerun."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="alone_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/alone_{robot}_{method}.json",
)
