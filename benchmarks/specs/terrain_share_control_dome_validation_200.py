"""The control of ``terrain_share_dome_validation_200``: the shipped WAM model on the same scenes,
``geometric_refined`` only. The rule is ``terrain_share_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="terrain_share_control_dome_validation_200",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=200,
    out="results/terrain_share_control_dome_200_{robot}_{method}.json",
    options={"classes": ("upturned_bowl",), "model": None},
)
