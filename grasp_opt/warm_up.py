"""Load the planner's compiled loops once per process, before any plan is timed (see :mod:`grasp_opt.jit`)."""

from __future__ import annotations

import numpy as np

from grasp_opt.methods.geometric import capped_heights, complete_to_support
from grasp_opt.methods.section_grasps import _band_intervals, _least_width, _level_widths
from grasp_opt.methods.section_profile import opening_test, section_edges, section_profile
from grasp_opt.perception.cloud import median_depth
from grasp_opt.perception.grid import Grid
from grasp_opt.perception.point_groups import PointGroups
from grasp_opt.perception.proximity import Proximity, any_below, any_within, first_touch, sweep_blocked
from grasp_opt.score.features.tally import tally
from grasp_opt.score.image_features import _zoom_linear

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
    table = np.stack([pts, pts])
    groups, flat = PointGroups.build(table), PointGroups.build(pts)
    for prox in (Proximity.build(pts, 0.003), Proximity.build(pts * 1e3, 0.003)):  # dense and sparse maps
        any_within(prox, pts, 0.003)
        first_touch(prox, pts[None], T[:3, :3], T[:3, 3], 0, 0.002)
        first_touch(prox, table, T[:3, :3], T[:3, 3], 0, 0.002, groups)
        sweep_blocked(prox, pts, flat, T[:3, :3], T[:3, 3], np.linspace(0.1, 0.0, 6), 0.003, 0.003)
        any_below(table, groups, T[:3, :3], T[:3, 3], 0, 2, 0.0)
    _least_width(pts[:, :2].copy(), np.eye(2))
    _band_intervals(pts[:, 0].copy(), pts[:, 2].copy(), 0.0, 0.03)
    _level_widths(pts[:, 0].copy(), pts[:, 2].copy(), np.array([0.0, 0.005]), 0.004, 0.005)
    median_depth(np.ones((3, 4)))
    _zoom_linear(np.ones((2, 3)), (2.0, 2.0))
    complete_to_support(pts, -0.01, 0.004, 0.003)
    capped_heights(pts, 0.75, 0.015)
    _WARM = True
