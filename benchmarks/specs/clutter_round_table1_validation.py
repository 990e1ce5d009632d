"""A second candidate after ``kitchen_round_table1_validation``'s failed its rule. That candidate (the shipped data
and 300 kitchens) gained in the fresh validation kitchens (lift 61 of 96 against 54, 12 : 5; robust 57 against 52,
11 : 6) and lost Table 1 validation (robust 87 of 114 against 89, 4 : 6) and the terrain (31 of 47 against 33, 1 :
3). This one adds a terrain round, 150 terrains of training classes (a block or a bowl the target), labelled the
same way:

    grasp-opt dataset --robot wam_barrett --out data/wam_barrett_terrain1 --scenes 150 --seed 4 --source planner \\
        --method geometric --kind clutter_terrain --model grasp_opt/models/wam_barrett.json --explore-per-success 2
    grasp-opt train --data data/wam_barrett_train data/wam_barrett_kitchen1 data/wam_barrett_terrain1 \\
        --validation data/wam_barrett_val --label robust --out models/wam_barrett_clutter1.json

The candidate ``models/wam_barrett_clutter1.json``, ``geometric_refined`` on the scenes of
``fingers_solid_table1_validation`` (WAM). Pre-registered, with ``clutter_round_table2_validation_200``,
``clutter_round_kitchen_meshes_validation_200``, ``clutter_round_terrain_validation``,
``clutter_round_dome_validation`` and ``clutter_round_visor_validation``, before the candidate was trained, with
the rule of ``kitchen_round_table1_validation`` against the same controls. The same validation scenes chose against
the first candidate: a second choice on them."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="clutter_round_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/clutter_round_{robot}_{method}.json",
    options={"model": "models/wam_barrett_clutter1.json"},
)
