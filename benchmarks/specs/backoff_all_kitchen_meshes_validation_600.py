"""``GeometricConfig.backoff_scope`` "all" (run at the commit that makes it the default), ``geometric_refined``
only, on the scenes of ``backoff_all_control_kitchen_meshes_validation_600``. The rule and the controls are
``backoff_all_table1_validation``'s."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_all_kitchen_meshes_validation_600",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=20,
    seed_offset=600,
    out="results/backoff_all_kitchen_meshes_validation_600_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True, "model": None},
)
