"""``dishwasher``: a rack (base grid + rows of vertical tines) with plates standing in slots, bowls and mugs
tilted (the paper's Table 3)."""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.spatial.transform import Rotation

from sim.errors import SceneError
from sim.objects import make_object
from sim.placement import resting_height, static_box_xml
from sim.scene_kinds.base import SceneContents, SceneKind

__all__ = ["Dishwasher"]

TINE_RADIUS = 0.003  # m
TINE_HALF_LENGTH = 0.06  # m: tines 12 cm tall, as in a dishwasher's lower rack, hold a dinner plate upright


#: The item kinds a rack holds by default (the paper's Table 3).
ITEM_KINDS = ("plate", "bowl", "mug")
#: How much higher than on the table scenes the robot's base stands at the rack by default (m): 0, the table scenes'
#: mount. ``mount_raise_m`` stands it higher, as STAIR 1 carried its arm on a mobile base above the rack; measured
#: on the validation racks, 0.15 m unloaded fewer items than 0 (docs/decisions.md).
MOUNT_RAISE_M = 0.0


class Dishwasher(SceneKind):
    """Options: ``n_objects`` (three or more; default 3-4) and ``kinds`` (the item kinds the items after the
    target are drawn from, uniformly: a subset of :data:`ITEM_KINDS` in that order, default all three; plates and
    bowls only, ``("plate", "bowl")``, make a rack of training classes) and ``mount_raise_m`` (:meth:`place`). The
    target (a plate) stands in a middle slot, within the robot's reach. The default draws exactly what it did
    before the options existed, so a seed gives the same rack."""

    name = "dishwasher"
    stream = 3

    def place(self, layout, mount_raise_m: float = MOUNT_RAISE_M, **options):
        """The robot's base ``mount_raise_m`` (m, >= 0; default :data:`MOUNT_RAISE_M`) higher than on the table
        scenes, the rack and the camera where they were."""
        if isinstance(mount_raise_m, bool) or not isinstance(mount_raise_m, int | float) or not mount_raise_m >= 0:
            raise SceneError(f"dishwasher mount_raise_m must be a number of metres >= 0; got {mount_raise_m!r}")
        T = layout.transform_base_to_world.copy()
        T[2, 3] += float(mount_raise_m)
        return dataclasses.replace(layout, transform_base_to_world=T)

    def build(
        self,
        rng,
        layout,
        n_objects: int | None = None,
        kinds: tuple[str, ...] | None = None,
        mount_raise_m: float = MOUNT_RAISE_M,
        **options,
    ):
        if options:
            raise SceneError(f"scene kind 'dishwasher' takes n_objects, kinds and mount_raise_m; got {sorted(options)}")
        kinds = ITEM_KINDS if kinds is None else tuple(kinds)
        if not kinds or len(set(kinds)) != len(kinds) or any(k not in ITEM_KINDS for k in kinds):
            raise SceneError(f"dishwasher kinds must be distinct items of {ITEM_KINDS}; got {kinds!r}")
        n = n_objects if n_objects is not None else int(rng.integers(3, 5))
        if n < 3:
            raise SceneError(f"dishwasher scenes hold three or more items; got n_objects={n}")
        cx, cy = layout.region_centre[:2]
        static = [static_box_xml("rack_base", (0.16, 0.22, 0.004), (cx, cy, 0.004), "0.8 0.8 0.85 1")]
        slots_y = np.linspace(cy - 0.16, cy + 0.16, 9)
        for k, y in enumerate(slots_y):
            for j, dx in enumerate((-0.06, 0.06)):
                static.append(
                    f'<geom name="tine_{k}_{j}" type="capsule" size="{TINE_RADIUS:g} {TINE_HALF_LENGTH:g}" '
                    f'pos="{cx + dx:g} {y:g} {0.008 + TINE_HALF_LENGTH:g}" '
                    'rgba="0.8 0.8 0.85 1" condim="4"/>'
                )
        items = ["plate"] + [kinds[int(rng.integers(len(kinds)))] for _ in range(n - 1)]
        middle = len(slots_y) // 2 - 1
        free_slots = [s for s in rng.permutation(len(slots_y) - 1) if s not in (middle, middle + 1)]
        free_slots.append(middle + int(rng.integers(2)))
        specs, poses = [], []
        for i, c in enumerate(items):
            spec = make_object(
                c, int(rng.integers(1 << 30)), size="small" if c != "plate" else "medium", name=f"object_{i}"
            )
            slot = int(free_slots.pop())
            y = (slots_y[slot] + slots_y[slot + 1]) / 2
            tilt = rng.uniform(-0.15, 0.15)
            if c == "plate":  # standing on its rim between two rows of tines
                R0 = Rotation.from_euler("x", np.pi / 2 + tilt).as_matrix()
            elif c == "bowl":
                R0 = Rotation.from_euler("x", np.pi / 2 + 0.4 + tilt).as_matrix()
            else:
                R0 = Rotation.from_euler("x", np.pi + tilt).as_matrix()  # mug upside down
            T = np.eye(4)
            T[:3, :3] = R0
            T[:3, 3] = [cx + rng.uniform(-0.01, 0.01), y, resting_height(spec, R0, floor=0.008)]
            specs.append(spec)
            poses.append(T)
        return SceneContents(specs, poses, static, target=0)
