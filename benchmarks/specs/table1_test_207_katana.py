"""Table 1 on the test split after the rows whose contacts do not cradle the body are bounded against backing off in a
refinement (``GeometricConfig.backoff_scope`` "cradle"; ``backoff_cradle_table1_validation``), on scenes no earlier
Table 1 test run used (offset 207): the Katana, the 13 novel classes, 20 poses each, ``geometric`` and
``geometric_refined`` (the default method) on the same scenes. To be run only if the validation rule of
``backoff_cradle_table1_validation`` held (the "all" scope these specs first named failed its rule and never ran
them).
Pre-registered before the run:
1. #23's target: the Katana's Table 1 at 0.9 of its own ceiling from the independent calibration (robust success
   reported beside the lift); #22's: refinement adding at least 10 points of robust success over its unrefined
   seeds. "cradle" bounds the Katana rows whose contacts do not cradle the body (it has no tripod).
2. The comparison below, on fresh scenes."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_207_katana",
    benchmark="table1",
    split="test",
    robots=("katana_gripper",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=207,
    out="results/table1_{robot}_{method}_offset207.json",
    comparison=Comparison(
        question="On the novel classes, on fresh scenes, with the non-cradling rows bounded against backing off, does "
        "refining geometric's grasps (geometric_refined) hold more or less often under the disturbance than "
        "geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
