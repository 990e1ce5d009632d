"""Does the first planner-choice round help? The WAM model trained on the 1,000 random-label training scenes and
the round's scenes together (`models/wam_barrett_round1.json`: `grasp-opt train --data data/wam_barrett_train
data/wam_barrett_round1 --validation data/wam_barrett_val --label robust`; the round labels the shipped model's
top rows and their refinements, `grasp-opt dataset --source planner --seed 1`), against the shipped model
(round 0). Table 1 on the validation split, the scenes of `refinement_control_validation` (offset 5000, 6 poses
each), `geometric_refined` and `paper`, where the planner's choice is executed with the arm. The pre-registered
question, by the sign test on robust success, scene by scene against
`results/wam_model_ws_wam_barrett_geometric_refined.json` and `..._paper.json` (round 0, the same scenes and
planner code): does `geometric_refined` hold more often with the round-1 model? It replaces the shipped model if
`geometric_refined` wins more of the discordant scenes than it loses and `paper` loses no more than it wins."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wam_round1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined", "paper"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/wam_round1_{robot}_{method}.json",
    options={"model": "models/wam_barrett_round1.json"},
)
