"""Table 1 on the test split after a pinch is kept off sections its open fingertips barely clear
(``GeometricConfig.pinch_width_slack`` 0.0045 m; ``width_slack_table1_validation``), on scenes no earlier Table 1
test run used (offset 207): both robots, the 13 novel classes, 20 poses each, ``geometric`` and
``geometric_refined`` (the default method) on the same scenes. To be run only if the validation rule of
``width_slack_table1_validation`` held.
Pre-registered before the run:
1. #23's targets, read from ``geometric_refined``: helmet at least 80% lift, coil of wire at least 60%, every class
   at least 60%, overall lift at least 90% (robust success reported beside each), and which grasp family each
   class's executed grasps used; the Katana's Table 1 at 0.9 of its ceiling. #22's: overall lift at least 85% and
   robust at least 76% (WAM); refinement adding at least 10 points of robust success over its unrefined seeds.
2. The comparison below, on fresh scenes."""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="width_slack_table1_test",
    benchmark="table1",
    split="test",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=207,
    out="results/table1_{robot}_{method}_offset207.json",
    comparison=Comparison(
        question="On the novel classes, on fresh scenes, with the pinches kept off the sections their open fingertips "
        "barely clear, does refining geometric's grasps (geometric_refined) hold more or less often under the "
        "disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
