"""Clutter (the paper's Table 2): more than five objects, touching allowed; shared by the two clutter kinds."""

from __future__ import annotations

import dataclasses

from sim.errors import SceneError
from sim.objects import ObjectSpec, make_object
from sim.placement import place_objects
from sim.scene_kinds.base import SceneContents

__all__ = ["clutter_contents"]


def clutter_contents(
    rng, layout, pool, target_classes, n_objects: int | None, small_extras: bool, static=None, extras=()
) -> SceneContents:
    """``n_objects`` (default 6-8) objects: the target of one of ``target_classes`` first, the rest drawn
    uniformly from ``pool`` (classes; plates, bowls and blocks made small when ``small_extras``) and ``extras``
    (ready :class:`sim.objects.ObjectSpec`, e.g. loaded meshes; each draw a copy named as the scene's objects are),
    placed in the region grown by 20 cm. Without ``extras`` a seed draws what it drew before they existed."""
    n = n_objects if n_objects is not None else int(rng.integers(6, 9))
    if n < 6:
        raise SceneError(f"clutter scenes hold more than five objects; got n_objects={n}")
    static = list(static or [])
    extras = tuple(extras)
    choices = tuple(pool) + extras
    first = target_classes[int(rng.integers(len(target_classes)))]
    classes = [first] + [choices[int(rng.integers(len(choices)))] for _ in range(n - 1)]
    specs = []
    for i, c in enumerate(classes):
        if isinstance(c, ObjectSpec):
            specs.append(dataclasses.replace(c, name=f"object_{i}"))
            continue
        size = "small" if small_extras and c in ("plate", "bowl", "block") and i > 0 else None
        specs.append(make_object(c, int(rng.integers(1 << 30)), size=size, name=f"object_{i}"))
    poses = place_objects(rng, specs, layout, region_scale=1.0, clutter_margin=0.2)
    return SceneContents(specs, poses, static, target=0)
