"""Table 2's terrain on the validation split: the uneven ground of ``clutter_terrain`` at held-out seeds (from
``benchmarks.table2.VALIDATION_TERRAIN_SEED_BASE``), the target a block or a bowl (training classes, in place of the
test's cardboard tubes and rocks), the other objects training classes only (plates, bowls, blocks), the target found
by the planner's segmenter, 20 trials per target class, `geometric` and `geometric_refined` on the same scenes. A
yardstick for the terrain where a cause may be looked for (the test terrain lifted 56-63% on new scenes at offset
157). Pre-registered: does refining geometric's grasps hold more or less often on the validation terrain (robust
success, exact sign test on the scenes where the two differ)?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_terrain_validation",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=0,
    out="results/table2_terrain_validation_{robot}.json",
    comparison=Comparison(
        question="On the validation terrain, does refining geometric's grasps (geometric_refined) hold more or less "
        "often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
    options={"max_scenes": 80, "kinds": ("clutter_terrain",)},
)
