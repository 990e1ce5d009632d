"""The hand's pre-shape kept by refinement (``RefineOptions.hand`` "fixed") on the visored validation dome,
``geometric_refined`` only. The rule and the controls are ``hand_fixed_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="hand_fixed_visor_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/hand_fixed_visor_{robot}_{method}.json",
    options={"classes": ("visored_dome",)},
)
