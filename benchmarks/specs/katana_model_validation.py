"""Does the Katana model trained on the 1,000 training scenes of robust labels, with the within-scene fit
(`models/katana_gripper_ws.json`, from `grasp-opt train --data data/katana_gripper_train --validation
data/katana_gripper_val --label robust`), plan at least as well as the shipped model it would replace? Table 1 on the
validation split, the scenes of `refinement_control_validation` (offset 5000, 6 poses each), `geometric_refined`
(the default method: the model is refinement's objective) and `paper` (the model ranks the samples). The
pre-registered question, by the sign test on robust success, scene by scene against
`results/refinement_control_katana_gripper_geometric_refined.json` (the shipped model, the same scenes and planner
code): does `geometric_refined` with the new model hold more or less often? The model ships unless it holds
significantly less often (p < 0.05 against it)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="katana_model_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined", "paper"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/katana_model_ws_{robot}_{method}.json",
    options={"model": "models/katana_gripper_ws.json"},
)
