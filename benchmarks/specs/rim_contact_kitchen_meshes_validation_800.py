"""``GeometricConfig.rim_contact_depth`` 0.015 (run at the commit that makes it the default), ``geometric_refined``
only, on the scenes of ``rim_contact_control_kitchen_meshes_validation_800``. The rule and the controls are
``rim_contact_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_kitchen_meshes_validation_800",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=800,
    out="results/rim_contact_kitchen_meshes_validation_800_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True, "model": None},
)
