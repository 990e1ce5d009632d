"""``clutter_kitchen``: plates, bowls, mugs, blocks and apples; target a plate or a bowl."""

from __future__ import annotations

from sim.errors import SceneError
from sim.objects import ObjectSpec
from sim.scene_kinds.base import SceneKind
from sim.scene_kinds.clutter import clutter_contents

__all__ = ["ClutterKitchen"]

POOL = ("plate", "bowl", "mug", "block", "apple")
TARGETS = ("plate", "bowl")


class ClutterKitchen(SceneKind):
    """Options: ``n_objects`` (more than five; default 6-8), ``pool`` (the classes the other objects are drawn
    from: a subset of :data:`POOL`, default all of it; the validation split's scenes take the training classes
    only) and ``extras`` (ready :class:`sim.objects.ObjectSpec`, e.g. loaded meshes, drawn alongside the pool's
    classes). Plates, bowls and blocks besides the target are small."""

    name = "clutter_kitchen"
    stream = 2

    def build(
        self,
        rng,
        layout,
        n_objects: int | None = None,
        pool: tuple[str, ...] | None = None,
        extras: tuple[ObjectSpec, ...] = (),
        **options,
    ):
        if options:
            raise SceneError(f"scene kind 'clutter_kitchen' takes n_objects, pool and extras; got {sorted(options)}")
        if pool is not None:
            pool = tuple(pool)
            if not pool or set(pool) - set(POOL):
                raise SceneError(f"clutter_kitchen's pool must be classes of {', '.join(POOL)}; got {pool!r}")
        extras = tuple(extras)
        wrong = [type(e).__name__ for e in extras if not isinstance(e, ObjectSpec)]
        if wrong:
            raise SceneError(f"clutter_kitchen's extras must be sim.objects.ObjectSpec (loaded meshes); got {wrong}")
        pool = POOL if pool is None else pool
        return clutter_contents(rng, layout, pool, TARGETS, n_objects, small_extras=True, extras=extras)
