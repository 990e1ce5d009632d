"""``geometric`` (the rule alone) at ``GeometricConfig.top_cap_quantile`` 0.75 on the scenes of
``top_cap_table1_validation`` (offset 5000, 6 poses each, both robots). Pre-registered question: with the capped top,
which of ``geometric`` and ``geometric_refined`` holds more often on Table 1's validation split (robust success,
paired on the same trials; read against ``top_cap_{robot}_geometric_refined``)? The default method stays
``geometric_refined`` unless ``geometric`` holds more often on both robots together and on the validation dome."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="top_cap_geometric_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett", "katana_gripper"),
    methods=("geometric",),
    trials_per_unit=6,
    seed_offset=5000,
    out="results/top_cap_{robot}_{method}.json",
)
