"""The table as an obstacle for the approach: a box under the perceived support surface.

The support plane's points are in the cloud (its octree), but only where the camera saw them, and an
octree is a shell: nothing keeps a link from passing under the table top where it was not seen, or from
passing through it between two voxels. The box spans the support points' horizontal extent (world x-y,
the points within ``SUPPORT_BAND_M`` of ``support_z``), from ``clearance`` below the support surface down
``depth`` metres, so a path never dives under the table. It sits below the surface's octree voxels, so it
never blocks a pre-grasp the cloud allows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_opt.perception.cloud import SUPPORT_BAND_M, PreparedCloud

__all__ = ["SupportBox", "support_obstacle"]


@dataclass(frozen=True)
class SupportBox:
    """A box obstacle: ``half_extents`` (m) about the origin of ``transform_box_to_world`` (4x4)."""

    half_extents: np.ndarray
    transform_box_to_world: np.ndarray


def support_obstacle(cloud: PreparedCloud, clearance: float = 0.03, depth: float = 0.5) -> SupportBox | None:
    """The box under ``cloud``'s support surface (see the module text), or None without a support plane.
    ``clearance``: gap (m) between the support surface and the box top; ``depth``: box height (m)."""
    if cloud.support_z is None:
        return None
    pts = cloud.points
    on = pts[np.abs(pts[:, 2] - cloud.support_z) <= SUPPORT_BAND_M]
    if len(on) < 10:
        return None
    lo, hi = on[:, :2].min(axis=0), on[:, :2].max(axis=0)
    top = cloud.support_z - clearance
    T = np.eye(4)
    T[:2, 3] = (lo + hi) / 2
    T[2, 3] = top - depth / 2
    half = np.array([max((hi[0] - lo[0]) / 2, 1e-3), max((hi[1] - lo[1]) / 2, 1e-3), depth / 2])
    return SupportBox(half, T)
