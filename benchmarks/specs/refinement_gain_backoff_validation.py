"""How much does refinement add to geometric's own grasps at the tripod's back-off bound? Table 1 on the validation
split, `geometric` on the scenes of `tripod_backoff_table1_validation` (offset 5000, 6 poses each, wam_barrett), whose
`geometric_refined` arm (the same code, models and scenes) it is paired with; the Katana's code is unchanged since
`refinement_gain_validation`. Pre-registered before the run: #22's target, refinement adding at least 10 points of
robust success over its unrefined seeds on validation, by the exact sign test on the scenes where the two differ
(p < 0.05)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="refinement_gain_backoff_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/refinement_gain_backoff_{robot}_{method}.json",
)
