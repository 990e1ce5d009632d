"""``kitchen_control_validation_200`` with the mesh neighbours (``mesh_neighbours``: the kitchen's other objects
from the training classes and the nine small validation meshes), on the same seeds (offset 200). Its docstring holds
the question; pre-registered with it, no shipping rule."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="kitchen_meshes_control_validation_200",
    benchmark="table2",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined", "geometric_random_step"),
    trials_per_unit=20,
    seed_offset=200,
    out="results/kitchen_meshes_control_validation_200_{robot}.json",
    options={"max_scenes": 80, "mesh_neighbours": True},
    comparison=Comparison(
        question="In a validation kitchen with mesh neighbours (offset 200), does refinement's step "
        "(geometric_refined) lift less often than a random step of the same length (geometric_random_step)?",
        arms=("geometric_random_step", "geometric_refined"),
        outcome="success",
    ),
)
