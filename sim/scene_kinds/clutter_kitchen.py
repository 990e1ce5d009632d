"""``clutter_kitchen``: plates, bowls, mugs, blocks and apples; target a plate or a bowl."""

from __future__ import annotations

from sim.errors import SceneError
from sim.scene_kinds.base import SceneKind
from sim.scene_kinds.clutter import clutter_contents

__all__ = ["ClutterKitchen"]

POOL = ("plate", "bowl", "mug", "block", "apple")
TARGETS = ("plate", "bowl")


class ClutterKitchen(SceneKind):
    """Options: ``n_objects`` (more than five; default 6-8) and ``pool`` (the classes the other objects are drawn
    from: a subset of :data:`POOL`, default all of it; the validation split's scenes take the training classes
    only). Plates, bowls and blocks besides the target are small."""

    name = "clutter_kitchen"
    stream = 2

    def build(self, rng, layout, n_objects: int | None = None, pool: tuple[str, ...] | None = None, **options):
        if options:
            raise SceneError(f"scene kind 'clutter_kitchen' takes n_objects and pool; got {sorted(options)}")
        if pool is not None:
            pool = tuple(pool)
            if not pool or set(pool) - set(POOL):
                raise SceneError(f"clutter_kitchen's pool must be classes of {', '.join(POOL)}; got {pool!r}")
        return clutter_contents(rng, layout, POOL if pool is None else pool, TARGETS, n_objects, small_extras=True)
