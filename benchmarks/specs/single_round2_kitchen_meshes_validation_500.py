"""The second round's candidate WAM model (``models/wam_barrett_single2.json``), ``geometric_refined`` only, on
the scenes of ``single_round2_control_kitchen_meshes_validation_500``. The rule and the controls are
``single_round2_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="single_round2_kitchen_meshes_validation_500",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=500,
    out="results/single_round2_kitchen_meshes_validation_500_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True, "model": "models/wam_barrett_single2.json"},
)
