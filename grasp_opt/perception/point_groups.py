"""Bounding spheres of groups of a hand table's points, so that compiled proximity loops skip whole groups.

A table of points ``(rows, P, 3)`` (hand frame, m: a finger along its closing, one row per closing value; or
``(P, 3)``, one row) is split once into groups of points that lie close together in its first and last rows
(cells of :data:`GROUP_CELL`; a finger's points on one link move together, so a group stays small in every
row). Each row has each group's bounding sphere (the centroid of its points and the largest distance from it),
and each group the distance its points can have travelled since the first row (the sum of its points' largest
step from row to row). A loop that knows a lower bound on the distance from a sphere's centre to the object
(:class:`grasp_opt.perception.proximity.Proximity`) skips a group whose bound less its radius exceeds the distance it
tests by some slack, and the later rows until the group has travelled that slack; the points of the groups it
does not skip are tested one by one, so the answers are those of testing every point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GROUP_CELL", "PointGroups", "point_groups"]

GROUP_CELL = 0.02  # m: points in one such cell of the first row and one of the last row are one group


@dataclass(frozen=True)
class PointGroups:
    """A partition of a table's ``P`` points into ``G`` groups, their bounding spheres per row and how far their
    points can have travelled from row to row (hand frame, m)."""

    order: np.ndarray  # (P,) int64: the point indices, group by group (ascending within a group)
    starts: np.ndarray  # (G + 1,) int64: group g is order[starts[g]:starts[g + 1]]
    centres: np.ndarray  # (rows, G, 3) float64: each group's centroid per row
    radii: np.ndarray  # (rows, G) float64: the largest distance of a group's points from its centroid
    travel: np.ndarray  # (rows, G) float64: sum over the rows before of the largest step of a group's points

    @classmethod
    def build(cls, table: np.ndarray, cell: float = GROUP_CELL) -> PointGroups:
        """The groups of ``table`` ``(rows, P, 3)`` or ``(P, 3)`` (hand frame, m)."""
        table = np.asarray(table, dtype=np.float64)
        if table.ndim == 2:
            table = table[None]
        rows, P = table.shape[:2]
        if P == 0:
            empty = np.zeros(0, dtype=np.int64)
            return cls(
                empty, np.zeros(1, dtype=np.int64), np.zeros((rows, 0, 3)), np.zeros((rows, 0)), np.zeros((rows, 0))
            )
        ij = np.hstack([np.floor(table[0] / cell), np.floor(table[-1] / cell)]).astype(np.int64)
        ij -= ij.min(axis=0)
        span = ij.max(axis=0) + 1
        key = np.zeros(P, dtype=np.int64)
        for d in range(6):  # one integer per pair of cells (a table spans a few dozen cells per axis)
            key = key * span[d] + ij[:, d]
        _, label = np.unique(key, return_inverse=True)
        order = np.argsort(label, kind="stable").astype(np.int64)
        counts = np.bincount(label)
        starts = np.r_[0, np.cumsum(counts)].astype(np.int64)
        grouped = table[:, order]  # (rows, P, 3), group by group
        centres = np.add.reduceat(grouped, starts[:-1], axis=1) / counts[None, :, None]
        dist = np.linalg.norm(grouped - np.repeat(centres, counts, axis=1), axis=2)  # (rows, P)
        radii = np.maximum.reduceat(dist, starts[:-1], axis=1)
        travel = np.zeros((rows, len(counts)))
        if rows > 1:
            step = np.maximum.reduceat(np.linalg.norm(np.diff(grouped, axis=0), axis=2), starts[:-1], axis=1)
            travel[1:] = np.cumsum(step, axis=0)
        return cls(order, starts, centres, radii, travel)

    def row(self, j: int) -> PointGroups:
        """The groups of row ``j`` alone (one row)."""
        return PointGroups(
            self.order, self.starts, self.centres[j : j + 1], self.radii[j : j + 1], np.zeros((1, len(self.starts) - 1))
        )

    @staticmethod
    def concatenate(parts: list[PointGroups], sizes: list[int]) -> PointGroups:
        """The groups of one-row tables of ``sizes`` points each, stacked in that order (a hand's palm points, then
        each finger's at one row), as one one-row table."""
        offsets = np.r_[0, np.cumsum(sizes)[:-1]].astype(np.int64)
        order = np.concatenate([g.order + o for g, o in zip(parts, offsets, strict=True)])
        starts = np.r_[0, np.cumsum(np.concatenate([np.diff(g.starts) for g in parts]))].astype(np.int64)
        centres = np.concatenate([g.centres[:1] for g in parts], axis=1)
        radii = np.concatenate([g.radii[:1] for g in parts], axis=1)
        return PointGroups(order, starts, centres, radii, np.zeros((1, len(starts) - 1)))


_CACHE: dict[int, tuple[np.ndarray, PointGroups]] = {}


def point_groups(table: np.ndarray) -> PointGroups:
    """:meth:`PointGroups.build` of ``table``, made once per array object (the hand tables are built once per
    robot and kept) and kept with a reference to it."""
    hit = _CACHE.get(id(table))
    if hit is not None and hit[0] is table:
        return hit[1]
    groups = PointGroups.build(table)
    if len(_CACHE) > 256:
        _CACHE.clear()
    _CACHE[id(table)] = (table, groups)
    return groups
