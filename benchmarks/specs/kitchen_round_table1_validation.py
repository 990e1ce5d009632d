"""Does a score trained also on the kitchen, where refinement goes there, make refinement lift in the kitchen without
losing Table 1? In the validation kitchens ``geometric_refined`` lifts less than the rule, and less than a random
step of its length (``kitchen_control_validation_200``): the shipped WAM score, trained on one object on a table,
climbs into failures among neighbours. The kitchen round labels the rule's first rows and their accepted refinements
(and perturbed copies of the successes) in 300 kitchens of training classes:

    grasp-opt dataset --robot wam_barrett --out data/wam_barrett_kitchen1 --scenes 300 --seed 3 --source planner \\
        --method geometric --kind clutter_kitchen --model grasp_opt/models/wam_barrett.json --explore-per-success 2
    grasp-opt train --data data/wam_barrett_train data/wam_barrett_kitchen1 --validation data/wam_barrett_val \\
        --label robust --out models/wam_barrett_kitchen1.json

The candidate ``models/wam_barrett_kitchen1.json``, on the scenes of ``fingers_solid_table1_validation`` (WAM;
``geometric_refined`` and ``paper``). Pre-registered, with ``kitchen_round_table2_validation_200``,
``kitchen_round_kitchen_meshes_validation_200``, ``kitchen_round_terrain_validation``,
``kitchen_round_dome_validation`` and ``kitchen_round_visor_validation``, before the candidate was trained: it
replaces the shipped WAM model if, for ``geometric_refined`` against the shipped model's arms on the same scenes,
(1) the two fresh kitchens of offset 200 together gain more lifts than they lose
(``kitchen_control_validation_200``, ``kitchen_meshes_control_validation_200``) and lose no more robust successes
than they gain; (2) these Table 1 validation trials (``fingers_solid_wam_barrett_geometric_refined``), (3) the
validation terrain (``fingers_solid_terrain_validation``) and (4) the two domes together (``fingers_solid_dome_*``,
``fingers_solid_visor_*``) each lose no more robust successes than they gain. ``paper``'s arm is reported, not part
of the rule (no run of the shipped model's ``paper`` on these scenes at this code is in ``results/``)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="kitchen_round_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined", "paper"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/kitchen_round_{robot}_{method}.json",
    options={"model": "models/wam_barrett_kitchen1.json"},
)
