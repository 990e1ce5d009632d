"""Load the planner's compiled loops once per process, before any plan is timed (see :mod:`grasp_opt.jit`)."""

from __future__ import annotations

import numpy as np

from grasp_opt.methods.section_profile import opening_test, section_edges, section_profile
from grasp_opt.perception.grid import Grid
from grasp_opt.perception.proximity import Proximity, any_within, first_touch
from grasp_opt.score.features.tally import tally

__all__ = ["warm_up"]

_WARM = False


def warm_up() -> None:
    """Load (or compile) every compiled loop of the planner now, once per process: one call each on tiny
    inputs whose types and memory layouts are those the planner passes (a hand rotation is a view into a
    4x4 transform, for instance), so that later calls find their machine code ready."""
    global _WARM
    if _WARM:
        return
    pts = np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]])
    box = ((-0.01, -0.01, -0.01), (0.01, 0.01, 0.01))
    tally(Grid.build(pts, 0.03), pts[:1], np.eye(3)[None], 0.03, (0.01, 0.02), 0.03, *box)
    T = np.eye(4)
    u, v, _, contact = section_profile(pts, pts[0], T[:3, :3], 0.02, 0.01, 0.95, 0.75)
    section_edges(u, v, float(contact) + 0.01)
    opening_test(np.zeros((2, 2, 3)), -0.01, 0.01, 0.01, np.cos(np.radians(30.0)))
    for prox in (Proximity.build(pts, 0.003), Proximity.build(pts * 1e3, 0.003)):  # dense and sparse maps
        any_within(prox, pts, 0.003)
        first_touch(prox, pts[None], T[:3, :3], T[:3, 3], 0, 0.002)
    _WARM = True
