"""``clutter_terrain``: rocks, tubes and others on uneven ground (low static bumps); target a tube or a rock."""

from __future__ import annotations

from sim.errors import SceneError
from sim.objects import CLASSES
from sim.placement import static_box_xml
from sim.scene_kinds.base import SceneKind
from sim.scene_kinds.clutter import clutter_contents

__all__ = ["ClutterTerrain"]

POOL = ("rock", "cardboard_tube", "ball", "apple", "block", "robot_arm_link")
TARGETS = ("cardboard_tube", "rock")


class ClutterTerrain(SceneKind):
    """Options: ``n_objects`` (more than five; default 6-8), ``targets`` (the classes the target is drawn from;
    default :data:`TARGETS`) and ``pool`` (the classes the other objects are drawn from, their plates, bowls and
    blocks made small as the kitchen's; default :data:`POOL`), any of :data:`sim.objects.CLASSES`."""

    name = "clutter_terrain"
    stream = 1

    def build(
        self,
        rng,
        layout,
        n_objects: int | None = None,
        targets: tuple[str, ...] | None = None,
        pool: tuple[str, ...] | None = None,
        **options,
    ):
        if options:
            raise SceneError(f"scene kind 'clutter_terrain' takes n_objects, targets and pool; got {sorted(options)}")
        if n_objects is not None and n_objects < 6:
            raise SceneError(f"clutter scenes hold more than five objects; got n_objects={n_objects}")
        for name, classes in (("targets", targets), ("pool", pool)):
            if classes is not None and (not tuple(classes) or set(classes) - set(CLASSES)):
                raise SceneError(
                    f"clutter_terrain's {name} must be object classes (sim.objects.CLASSES); got {classes!r}"
                )
        n = n_objects if n_objects is not None else int(rng.integers(6, 9))
        static = []
        for k in range(4):  # uneven ground: low static bumps
            x = layout.region_centre[0] + rng.uniform(-0.3, 0.3)
            y = rng.uniform(-0.45, 0.45)
            half = (rng.uniform(0.03, 0.08), rng.uniform(0.03, 0.08), 0.006)
            static.append(static_box_xml(f"terrain_{k}", half, (x, y, 0.006), "0.45 0.38 0.3 1"))
        return clutter_contents(
            rng,
            layout,
            POOL if pool is None else tuple(pool),
            TARGETS if targets is None else tuple(targets),
            n,
            small_extras=pool is not None,
            static=static,
        )
