"""Table 1 on the test split: the 13 novel classes, 20 poses each, both robots, the paper's method and the
geometric one on the same scenes; pre-registered: does the learned score lift more often than the geometric one?
A test run needs a clean commit and a fresh ``--seed-offset`` (101 is used)."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett", "katana_gripper"),
    methods=("paper", "geometric"),
    trials_per_unit=20,
    seed_offset=101,
    out="results/table1_{robot}_{method}.json",
    comparison=Comparison(
        question="Does the paper's learned score lift novel objects more often than the geometric method?",
        arms=("paper", "geometric"),
    ),
)
