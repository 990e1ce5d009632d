"""The scene-kind family: a :class:`SceneKind` fills a table with objects (:class:`SceneContents`)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from sim.layout import Layout
from sim.objects import ObjectSpec

__all__ = ["SceneContents", "SceneKind"]


@dataclass
class SceneContents:
    """What a kind puts on the table: object specs with their initial poses (``transform_object_to_world``,
    before settling), static MJCF parts (terrain, rack) and the index of the target object."""

    specs: list[ObjectSpec]
    poses: list[np.ndarray]
    static_xml: list[str] = field(default_factory=list)
    target: int = 0


class SceneKind(ABC):
    """One kind of scene. ``name`` chooses it; ``stream`` seeds its random stream (``[seed, stream]``), so a
    kind's scenes do not change when other kinds are added; a new kind takes a new number."""

    name: ClassVar[str]
    stream: ClassVar[int]

    def place(self, layout: Layout, **options) -> Layout:
        """The layout this kind's scenes use, from the robot's (:func:`sim.layout.layout_for`) and the scene's
        options (the same ones :meth:`build` gets): unchanged unless a kind needs the robot elsewhere (the
        dishwasher stands it on a higher mount)."""
        return layout

    @abstractmethod
    def build(self, rng: np.random.Generator, layout: Layout, **options) -> SceneContents:
        """The objects and static parts of one scene, from ``rng`` alone (same draws, same scene)."""
