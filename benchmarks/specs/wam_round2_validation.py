"""The WAM's second planner-choice round on validation, registered before the round's model was trained: does the
model trained on the 1,000 random-label scenes, the first round (`data/wam_barrett_round1`, 500 scenes of the
round-0 model's choices) and the second (`data/wam_barrett_round2`, 400 new scenes, seed 2, of the round-1
model's choices: `grasp-opt dataset --source planner --model models/wam_barrett_round1.json`), i.e.
`models/wam_barrett_round2.json` from `grasp-opt train --data data/wam_barrett_train data/wam_barrett_round1
data/wam_barrett_round2 --validation data/wam_barrett_val --label robust`, plan better than the shipped model?
Table 1 on the validation split, the scenes of `wam_model_validation` (offset 5000, 6 poses each),
`geometric_refined` and `paper`. The question, by the sign test on robust success, scene by scene against the
shipped model on the same scenes (`wam_shipped_validation`, run beside it): does `geometric_refined` hold more
often? Rule, as for round 1: the round-2 model replaces
the shipped one if `geometric_refined` wins more discordant scenes than it loses; `paper` (against
`results/image_v2_wam_barrett_paper.json`) is reported beside it."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wam_round2_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined", "paper"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/wam_round2_{robot}_{method}.json",
    options={"model": "models/wam_barrett_round2.json"},
)
