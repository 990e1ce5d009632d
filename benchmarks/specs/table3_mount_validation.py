"""Pre-registered (2026-12-23, before it ran): does standing the Katana 15 cm higher at the rack (the
``dishwasher`` kind's new default ``mount_raise_m`` = 0.15 m, from the arm's forward kinematics: on the table
scenes' mount its hand, pointing near straight down, reaches 1-9 cm above a standing plate's rim) unload more?

10 validation racks (plates and bowls, seeds from ``benchmarks.table3.VALIDATION_RACK_SEED_BASE``), at most 8
rounds each, ``geometric``, segmented target: this spec (mount raised 0.15 m) against
``table3_mount0_validation`` (the same racks on the mount of every Table 3 run so far). The question: items unloaded, in
total over the 10 racks, with the raised mount against without. Rule: the raised mount stays the default unless
it unloads fewer items; plate and bowl success per attempt are reported beside it."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="table3_mount_validation",
    benchmark="table3",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric",),
    trials_per_unit=10,
    seed_offset=0,
    out="results/table3_mount_validation_{robot}_{method}.json",
    options={"max_rounds": 8, "mount_raise_m": 0.15},
)
