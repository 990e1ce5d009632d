"""A fourth WAM candidate: the third candidate's data (the shipped data, the kitchen round and the single-object
round of the rule's rows) with the terrain round added. The third (``single_round_table1_validation``) gained in
the fresh validation kitchens (lift 73 of 100 against 67, robust 9 : 8) and on Table 1 validation (robust 5 : 3),
and lost one robust success each on the terrain (1 : 2) and the domes (0 : 1). The terrain round
(``data/wam_barrett_terrain1``, 150 terrains of blocks and bowls, labelled as the kitchen round was) is here beside
the single-object round, which the second candidate (kitchen and terrain rounds only) did not have:

    grasp-opt train --data data/wam_barrett_train data/wam_barrett_kitchen1 data/wam_barrett_single1 \\
        data/wam_barrett_terrain1 --validation data/wam_barrett_val --label robust \\
        --out models/wam_barrett_terrain_share.json

Measured on fresh validation scenes: Table 1 validation at seed offset 7000, the kitchens (with and without the
mesh neighbours) at offset 400, the terrain at offset 200, the two domes at offset 200; each beside a control run
of the shipped model on the same scenes (the ``terrain_share_control_*`` specs). Pre-registered before the
candidate was trained: for ``geometric_refined``, the candidate qualifies to replace the shipped WAM model if
(1) the two kitchens together gain more lifts than they lose and lose no more robust successes than they gain;
(2) Table 1 validation loses no more robust successes than it gains; (3) the terrain and the two domes together
lose no more robust successes than they gain. Part (3) pools the two small sets that the earlier rule judged
apart (40-54 scenes each, where a model no different from the shipped one fails a zero-margin test about half the
time); the third candidate fails it too (1 : 3). Replacing the model also needs the test tables re-measured."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="terrain_share_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=7000,
    out="results/terrain_share_{robot}_{method}.json",
    options={"model": "models/wam_barrett_terrain_share.json"},
)
