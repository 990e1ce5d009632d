"""The shipped WAM model (image classifier on image features version 2) with `geometric_refined` on the
validation scenes of `wam_model_validation` (offset 5000, 6 poses each): the control arm of
`wam_round2_validation`, and a check of whether the refitted image classifier changed `geometric_refined`'s
outcomes (`results/wam_model_ws_wam_barrett_geometric_refined.json`, the same grasp score and image weight 0 with
the version-1 classifier: the classifier can enter only through the candidate hand centres of a scene where the
rule finds no grasp and `geometric` falls back on the paper's sampler)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="wam_shipped_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/wam_shipped_{robot}_{method}.json",
)
