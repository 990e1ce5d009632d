"""Table 3 on the test split after the grasp checker's surface gap (`target_gap_table3_validation`), on racks no
earlier Table 3 test run used (offset 116: racks 70116-70125; offsets 101-106 shared most of theirs):
katana_gripper unloading 10 dishwasher racks (at most 8 rounds each), `geometric`, the target found by the planner's
segmenter, the table scenes' mount. Pre-registered before the run: #23's targets (plates at least 85%, bowls 75%,
mugs 60% of attempts), and the items unloaded per rack."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_test_116",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=116,
    out="results/table3_{robot}_{method}_offset116.json",
    options={"max_rounds": 8},
)
