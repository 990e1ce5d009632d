"""Table 3 on the test split after the fingers' approach check (`fingers_solid_table1_validation`; the validation
racks unloaded 14 items against 13), on racks no earlier Table 3 test run used (offset 126: racks 70126-70135):
katana_gripper unloading 10 dishwasher racks (at most 8 rounds each), `geometric`, the target found by the planner's
segmenter, the table scenes' mount. Pre-registered before the run: #23's targets (plates at least 85%, bowls 75%,
mugs 60% of attempts), and the items unloaded per rack."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_test_126",
    benchmark="table3",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=126,
    out="results/table3_{robot}_{method}_offset126.json",
    options={"max_rounds": 8},
)
