"""A third WAM candidate: the kitchen round beside a round of the rule's rows on single objects. The kitchen round's
candidate (``kitchen_round_table1_validation``) gained in the fresh validation kitchens (lift 61 of 96 against 54)
and lost 2 robust successes of 114 on Table 1 validation and 2 of 47 on the terrain; adding a terrain round
(``clutter_round_table1_validation``) lost the kitchen gain. This one keeps the single-object region's weight
with 300 single scenes of training classes labelled the way the kitchen round was (the rule's first rows, their
refinements, perturbed copies of the successes):

    grasp-opt dataset --robot wam_barrett --out data/wam_barrett_single1 --scenes 300 --seed 5 --source planner \\
        --method geometric --kind single --model grasp_opt/models/wam_barrett.json --explore-per-success 2
    grasp-opt train --data data/wam_barrett_train data/wam_barrett_kitchen1 data/wam_barrett_single1 \\
        --validation data/wam_barrett_val --label robust --out models/wam_barrett_single1.json

Measured on fresh validation scenes, not the ones that judged the first two candidates: Table 1 validation at seed
offset 6000, the kitchens (with and without the mesh neighbours) at offset 300, the terrain at offset 100, the two
domes at offset 100; each beside a control run of the shipped model on the same scenes (the ``single_round_control_*``
specs). Pre-registered before the candidate was trained: for ``geometric_refined``, the candidate qualifies to
replace the shipped WAM model if (1) the two kitchens together gain more lifts than they lose and lose no more
robust successes than they gain; (2) Table 1 validation, (3) the terrain and (4) the two domes together each lose no
more robust successes than they gain. Replacing it also needs the test tables re-measured with it."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=6000,
    out="results/single_round_{robot}_{method}.json",
    options={"model": "models/wam_barrett_single1.json"},
)
