"""The control of ``rim_contact_kitchen_meshes_validation_800``: the shipped setting (``rim_contact_depth`` None)
on the same scenes, ``geometric_refined`` only. The rule is ``rim_contact_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_control_kitchen_meshes_validation_800",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=800,
    out="results/rim_contact_control_kitchen_meshes_validation_800_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True, "model": None},
)
