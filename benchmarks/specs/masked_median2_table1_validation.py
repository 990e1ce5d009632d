"""The Katana's target depths at the median of its own mask's pixels, second candidate: as the failed
``masked_median_table1_validation`` (``GeometricConfig.masked_median_px`` 9, scope "pinch": only a hand without a
tripod table; the raw points kept where they are open at the top), and the raw points also kept where they are a
standing wall the wall pinches take (``GeometricGrasps._wall``: a plate in a rack, its wall's normal within 30 degrees
of level).

Why: the first candidate held more often on the Katana's Table 1 validation (offset 13000: robust 40 against 36,
7 : 3) but unloaded 7 items of its validation racks against 14 (offset 110). There the first round's items, the
same scene in both arms, lifted in 6 of 10 racks raw and 2 filtered (4 : 0 discordant, all plates by rim pinches).
Dev replays (used
validation scenes): with the standing-wall exemption those racks (offset 110) unload 13 items against 14 (plates 12
against 12); the Katana's Table 1 validation at offset 5000: see the CHANGELOG (the first candidate held 45 of 114
there against 38 raw).

This spec runs the variant (the default flipped to 9 in the commit that runs it) on fresh validation scenes beside
control runs of the shipped setting (None) at the commit before the flip, same scenes: the Katana's Table 1
validation at seed offset 14000 (``masked_median2_control_table1_validation``) and its dishwasher racks from offset
120 (``masked_median2_table3_validation``). Pre-registered before either ran: 9 replaces None as the default if (1)
the Katana's Table 1 validation gains more robust successes than it loses; (2) the racks unload no fewer items than
the control's. Then, and only then, ``masked_median2_table1_test`` runs (its docstring)."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="masked_median2_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("katana_gripper",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=14000,
    out="results/masked_median2_{robot}_{method}.json",
    options={"model": None},
)
