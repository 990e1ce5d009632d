"""Do the models with the image classifier of image features version 2 (`filterbank-context-v2`: the filter bank
plus 15 context maps; `models/<robot>_img2.json`, from `grasp-opt train --data data/<robot>_train --validation
data/<robot>_val --label robust` after `grasp-opt add-images`) plan at least as well as the shipped ones? Their
grasp scores are the shipped ones, bit for bit, and their image weights 0, as the shipped ones': only the image
classifier's candidate hand centres change, so only `paper` is run. Table 1 on the validation split, the scenes
of `wam_model_validation` and `katana_model_validation` (offset 5000, 6 poses each). The pre-registered question,
by the sign test on robust success, scene by scene against `results/wam_model_ws_wam_barrett_paper.json` and
`results/katana_model_ws_katana_gripper_paper.json` (the shipped models, the same scenes; the planner code
between them changed nothing `paper` computes with a version-1 classifier): does `paper` with the new classifier
hold more or less often? Each robot's model ships unless it holds significantly less often (p < 0.05 against
it). This spec runs the WAM; `image_v2_katana_validation` the Katana."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="image_v2_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("paper",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/image_v2_{robot}_{method}.json",
    options={"model": "models/wam_barrett_img2.json"},
)
