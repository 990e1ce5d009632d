"""Table 1 on the test split after the rows whose contacts do not cradle the body are bounded against backing off in a
refinement (``GeometricConfig.backoff_scope`` "cradle"; ``backoff_cradle_table1_validation``), on scenes no earlier
Table 1 test run used (offset 207): the WAM, the 13 novel classes, 20 poses each, ``geometric`` and
``geometric_refined`` (the default method) on the same scenes. To be run only if the validation rule of
``backoff_cradle_table1_validation`` held (the "all" scope these specs first named failed its rule and never ran
them).
Pre-registered before the run:
1. #23's targets, read from ``geometric_refined``: helmet at least 80% lift, coil of wire at least 60%, every class
   at least 60%, overall lift at least 90% (robust success reported beside each), and which grasp family each
   class's executed grasps used. #22's: overall lift at least 85%, robust at least 76%; refinement adding at least
   10 points of robust success over its unrefined seeds.
2. The comparison below, on fresh scenes."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_207",
    benchmark="table1",
    split="test",
    robots=("wam_barrett",),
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
