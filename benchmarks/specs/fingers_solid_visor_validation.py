"""The open fingers kept out of the neighbours on the straight approach, on the validation visored dome: the scenes
of ``visor_validation`` (its ``geometric_refined`` arm the control), ``geometric_refined`` only. The rule is
``fingers_solid_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="fingers_solid_visor_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    out="results/fingers_solid_visor_{robot}_{method}.json",
    options={"classes": ("visored_dome",)},
)
