"""Table 2 on the test split: clutter (uneven terrain: a cardboard tube or a rock; kitchen: a plate or a bowl), the
target found by the planner's segmenter, 20 trials per target class, the geometric method and the paper's on the
same scenes; pre-registered: does the learned score lift the target more often than the geometric one? A test
run needs a clean commit and a fresh ``--seed-offset`` (101 is used)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table2_test",
    benchmark="table2",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "paper"),
    trials_per_unit=20,
    seed_offset=101,
    out="results/table2_{robot}.json",
    comparison=Comparison(
        question="In clutter, does the paper's learned score lift the target more often than the geometric method?",
        arms=("paper", "geometric"),
    ),
    options={"max_scenes": 80},
)
