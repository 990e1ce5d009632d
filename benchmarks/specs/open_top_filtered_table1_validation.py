"""The open-top exemption asked of the Katana's filtered points too: ``GeometricConfig.open_top_filtered`` on (the
raw points are kept only where the masked median's points are open at the top as well, :func:`open_top` at any
height; off before). A hand without a tripod table only (the masked median's scope), so the WAM does not change.

Why: the raw range noise spreads a low closed target's seen top over 1-2 cm, and :func:`open_top` of the raw points
then reads it as open, so the masked median is skipped and the rule plans on a top 2-3 cm too high
(``benchmarks.completion_error``, validation offset 15000: the completion's top 0.1-1.0 cm above the true one with the
median, 1.7-3.6 cm without). On the filtered points closed targets dip at most 0.28 of their height, plates 0.40-0.67,
bowls 0.57-0.88. Dev replay (used validation scenes, offset 15000, the 14 Katana trials whose choice flips):
robust 2 : 0 (a block, a hammer); the sponges stay unlifted (its best-case sampled grasps lift 1 of 16).

This spec runs the variant (the default flipped in the commit that runs it) on fresh validation scenes beside control
runs of the shipped setting (off) at the commit before the flip, same scenes: the Katana's Table 1 validation at seed
offset 16000 (``open_top_filtered_control_table1_validation``) and its dishwasher racks from offset 140
(``open_top_filtered_table3_validation``, ``open_top_filtered_control_table3_validation``). Pre-registered before either
ran: on replaces off as the default if (1) the Katana's Table 1 validation gains more robust successes than it loses;
(2) the racks unload no fewer items than the control's. Then, and only then, ``open_top_filtered_table1_test`` runs."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="open_top_filtered_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=16000,
    out="results/open_top_filtered_{robot}_{method}.json",
    options={"model": None},
)
