"""Contacts just under the rim of a target open at the top (``GeometricConfig.rim_contact_depth`` 0.015 m, for the
targets ``open_top`` finds: a bowl, a plate, a cup). The completion down to the support fills the space under a
bowl's flared wall, so the rule's contacts, just under the widest completed section, sit 1-1.5 cm above the table
where the real wall is 2-3 cm further in: the closing fingers wedge under it and tip a small bowl onto its side
(the execution strips of validation bowls, Table 1 and kitchens). Replayed with ``geometric`` on 9 validation bowls
that ``geometric_refined`` had failed to lift, contacts 1.5 cm under the top lifted 7 (robust 2).

This spec runs the variant (the default flipped to 0.015 in the commit that runs it) on fresh validation scenes:
Table 1 validation at seed offset 11000 (both robots), the kitchens (with and without the mesh neighbours) at
offset 800 and the terrain at offset 600; each beside a control run of the shipped setting on the same scenes
(``rim_contact_control_*``, run at the commit before the flip). Pre-registered before either ran: for
``geometric_refined``, 0.015 replaces None as the default if (1) the kitchens and the terrain together (where
bowls are targets) gain more robust successes than they lose; (2) Table 1 validation and (3) the Katana's Table 1
validation each lose no more robust successes than they gain."""

from benchmarks.runner import Spec

SPEC = Spec(
    name="rim_contact_table1_validation",
    benchmark="table1",
    split="validation",
    robots=("wam_barrett",),
    methods=("geometric_refined",),
    trials_per_unit=6,
    seed_offset=11000,
    out="results/rim_contact_{robot}_{method}.json",
    options={"model": None},
)
