"""A fifth WAM candidate: a second round on the planner's own choices. The fourth candidate
(``terrain_share_table1_validation``: the shipped data, the kitchen, single-object and terrain rounds) gained in
the fresh validation kitchens (lift 7 : 4, robust 7 : 3) and on Table 1 validation (robust 11 : 3), and lost on the
two domes (robust 0 : 3; with the terrain 2 : 4), so it failed its rule. Every candidate so far lost robust
successes on the domes (1 : 2, 0 : 2, 0 : 1, 0 : 3). This one adds a single-object round labelled with the fourth
candidate itself as the labeller: the rule's first rows, their refinements by that candidate's score, and
perturbed copies of the successes, in 300 single scenes of training classes (seed 6), so that the score is
right where its own refinement goes:

    grasp-opt dataset --robot wam_barrett --out data/wam_barrett_single2 --scenes 300 --seed 6 --source planner \\
        --method geometric --kind single --model models/wam_barrett_terrain_share.json --explore-per-success 2
    grasp-opt train --data data/wam_barrett_train data/wam_barrett_kitchen1 data/wam_barrett_single1 \\
        data/wam_barrett_terrain1 data/wam_barrett_single2 --validation data/wam_barrett_val --label robust \\
        --out models/wam_barrett_single2.json

Measured on fresh validation scenes: Table 1 validation at seed offset 8000, the kitchens (with and without the
mesh neighbours) at offset 500, the terrain at offset 300, the two domes at offset 300; each beside a control run
of the shipped model on the same scenes (the ``single_round2_control_*`` specs). Pre-registered before the
candidate was trained, the fourth candidate's rule: for ``geometric_refined``, the candidate qualifies to replace
the shipped WAM model if (1) the two kitchens together gain more lifts than they lose and lose no more robust
successes than they gain; (2) Table 1 validation loses no more robust successes than it gains; (3) the terrain and
the two domes together lose no more robust successes than they gain. Replacing the model also needs the test
tables re-measured."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round2_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=8000,
    out="results/single_round2_{robot}_{method}.json",
    options={"model": "models/wam_barrett_single2.json"},
)
