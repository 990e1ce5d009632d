"""Table 1 on the test split after geometric's lift test and side fallback (`lift_test_validation`): the WAM, the
13 novel classes, 20 poses each, `geometric` and `geometric_refined` (the default method) on the same scenes, at a
seed offset no earlier test result used (107). Pre-registered before the run:

1. #23's targets, read from `geometric_refined`: helmet at least 80% lift, coil of wire at least 60%, every class
   at least 60%, overall lift at least 90% (robust success reported beside each), and which grasp family each
   class's executed grasps used. #22's: overall lift at least 85%, robust at least 76%.
2. The comparison below (a replication of offsets 104 and 105): does refining geometric's grasps hold more often
   under the disturbance than the same grasps unrefined?"""

from benchmarks.runner import Comparison, Spec

SPEC = Spec(
    name="table1_test_107",
    benchmark="table1",
    split="test",
    robots=("wam_barrett",),
    methods=("geometric", "geometric_refined"),
    trials_per_unit=20,
    seed_offset=107,
    out="results/table1_{robot}_{method}_offset107.json",
    comparison=Comparison(
        question="On the novel classes, with geometric's lift test and side fallback, does refining geometric's "
        "grasps (geometric_refined) hold more often under the disturbance than geometric's grasps unrefined?",
        arms=("geometric", "geometric_refined"),
        outcome="robust_success",
    ),
)
