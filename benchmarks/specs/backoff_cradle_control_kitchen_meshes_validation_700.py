"""The control of ``backoff_cradle_kitchen_meshes_validation_700``: the shipped setting (``backoff_scope`` "tripod")
on the same scenes, ``geometric_refined`` only. The rule is ``backoff_cradle_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_cradle_control_kitchen_meshes_validation_700",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=700,
    out="results/backoff_cradle_control_kitchen_meshes_validation_700_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True, "model": None},
)
