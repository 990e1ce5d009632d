"""The Katana's check of ``backoff_all_table1_validation`` (added before any of its runs had ended): the Katana's
rows are no tripod's, so "all" bounds every one of them where "tripod" bounded none. The variant,
``geometric_refined`` only, on Table 1 validation at seed offset 9000. The rule's part (4): the Katana's Table 1
validation loses no more robust successes than it gains."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="backoff_all_katana_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=9000,
    out="results/backoff_all_{robot}_{method}.json",
    options={"model": None},
)
