"""The fixed-size point sets one refinement solve sees, chosen once per seed (world frame, metres).

A solve moves the hand centre at most ``reach_m`` from its seed, so the points its smooth features and its
clearance constraints can see are known before it starts: the ``n_fine`` fine-cloud points nearest the seed's
centre (the 1-3 cm spheres, the 3 cm planarity, the nearest point, the finger gap), the ``n_coarse`` coarse
points nearest it within the hand radius + reach (8 cm sphere, enclosed box, symmetry, 6 cm planarity), and
for the clearance of the non-finger links the ``per_sphere`` fine points nearest each link sphere, at most
``n_clear`` in all. Each set is padded to its size with mask 0 (10 m away), so the symbolic problem's size
depends on these sizes only, never on the cloud. ``truncated`` says which set was full (points within reach
may be missing: the exact re-check still sees them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from grasp_opt.perception.cloud import CloudIndex
from grasp_opt.score.features.family import PCA_RADII_M

__all__ = ["Neighbourhood", "NeighbourhoodSizes"]

PAD_OFFSET_M = 10.0


@dataclass(frozen=True)
class NeighbourhoodSizes:
    """The sizes of a solve's point sets (the problem is built once per robot and sizes)."""

    n_fine: int = 160
    n_coarse: int = 192
    n_clear: int = 96
    per_sphere: int = 12
    reach_m: float = 0.02  # [m] how far the hand centre may move from its seed
    n_contact: int = 96  # surface points the contact constraints see (the nearest to the fingers at closure)
    contact_per_sphere: int = 8

    def validate(self) -> NeighbourhoodSizes:
        for name in ("n_fine", "n_coarse", "n_clear", "per_sphere", "n_contact", "contact_per_sphere"):
            if getattr(self, name) < 2:
                raise ValueError(f"NeighbourhoodSizes.{name} must be >= 2; got {getattr(self, name)}")
        if not 0.0 < self.reach_m <= 0.1:
            raise ValueError(f"NeighbourhoodSizes.reach_m must be in (0, 0.1] m; got {self.reach_m}")
        return self


def _padded(points: np.ndarray, idx: np.ndarray, n: int, far: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows ``idx`` of ``points`` padded to ``n`` rows at ``far`` (mask 0)."""
    idx = idx[:n]
    out = np.tile(far, (n, 1))
    mask = np.zeros(n)
    out[: len(idx)] = points[idx]
    mask[: len(idx)] = 1.0
    return out, mask


@dataclass
class Neighbourhood:
    """The padded point sets of one solve (``(N, 3)`` each, masks ``(N,)``) and the heights it needs."""

    fine: np.ndarray
    fine_mask: np.ndarray
    coarse: np.ndarray
    coarse_mask: np.ndarray
    clear: np.ndarray
    clear_mask: np.ndarray
    base_z: float  # the height features' base (support, or the lowest object point)
    support_z: float | None
    truncated: dict[str, bool] = field(default_factory=dict)

    @classmethod
    def around(
        cls,
        index: CloudIndex,
        centre: np.ndarray,
        hand_radius: float,
        sphere_centres: np.ndarray,
        sizes: NeighbourhoodSizes,
    ) -> Neighbourhood:
        """The sets around a seed with hand centre ``centre`` (3,) and link-sphere centres ``(S, 3)``."""
        centre = np.asarray(centre, dtype=np.float64).reshape(3)
        far = centre + [0.0, 0.0, PAD_OFFSET_M]
        d, i = index.tree.query(centre, k=sizes.n_fine)
        fine, fine_mask = _padded(index.points, i[np.isfinite(d)], sizes.n_fine, far)
        full_fine = bool(np.isfinite(d[-1]) and d[-1] < PCA_RADII_M[0] + sizes.reach_m)
        reach = hand_radius + sizes.reach_m
        d, i = index.coarse_tree.query(centre, k=sizes.n_coarse, distance_upper_bound=reach)
        coarse, coarse_mask = _padded(index.coarse_points, i[np.isfinite(d)], sizes.n_coarse, far)
        full_coarse = bool(np.isfinite(d[-1]))
        sc = np.asarray(sphere_centres, dtype=np.float64).reshape(-1, 3)
        if len(sc):
            d, i = index.tree.query(sc, k=sizes.per_sphere)
            d, i = d.ravel(), i.ravel()
            ok = np.isfinite(d)
            d, i = d[ok], i[ok]
            order = np.argsort(d, kind="stable")
            _, first = np.unique(i[order], return_index=True)
            chosen = i[order][np.sort(first)]
        else:
            chosen = np.zeros(0, dtype=int)
        clear, clear_mask = _padded(index.points, chosen, sizes.n_clear, far)
        base = index.support_z if index.support_z is not None else float(index.points[:, 2].min())
        return cls(
            fine,
            fine_mask,
            coarse,
            coarse_mask,
            clear,
            clear_mask,
            float(base),
            index.support_z,
            {"fine": full_fine, "coarse": full_coarse, "clear": len(chosen) > sizes.n_clear},
        )
