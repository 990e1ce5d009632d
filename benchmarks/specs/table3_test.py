"""Table 3 on the test split: katana_gripper unloading 10 dishwasher racks (at most 8 rounds each), the geometric
method, the target found by the planner's segmenter. A test run needs a clean commit and a fresh
``--seed-offset`` (101 and 103 are used; the next run takes 104)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_test",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=104,
    out="results/table3_{robot}_{method}.json",
    options={"max_rounds": 8},
)
