"""Refinement against its random-step control with the WAM model trained on the 1,000 training scenes (shipped
after `wam_model_validation`). The scenes of `refinement_control_validation` (validation, offset 5000, 6 poses
each), `geometric_refined` and `geometric_random_step` (each accepted step replaced by one of the same length in
a random direction that passes the same exact re-check). The pre-registered question, by the sign test on robust
success: does `geometric_refined` hold more often than the random-step control?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="refinement_control_model2_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined", "geometric_random_step"),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/refinement_control_model2_{robot}_{method}.json",
    comparison=Comparison(
        question="On validation, with the WAM model trained on 1,000 scenes, do geometric's grasps refined by the "
        "optimisation (geometric_refined) hold more often under the disturbance than the same seeds moved by a "
        "random step of the same length (geometric_random_step)?",
        arms=("geometric_refined", "geometric_random_step"),
        outcome="robust_success",
    ),
)
