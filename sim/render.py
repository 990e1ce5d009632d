"""Offscreen rendering with MuJoCo on the CPU (EGL by default; set MUJOCO_GL to change) and PNG output."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["OrbitCamera", "render_rgb", "save_png"]

from dataclasses import dataclass


@dataclass(frozen=True)
class OrbitCamera:
    """A free camera looking at ``lookat`` (world, m) from ``distance`` (m), azimuth/elevation in degrees."""

    lookat: tuple[float, float, float]
    distance: float
    azimuth: float = 135.0
    elevation: float = -25.0


# (id(model), height, width) -> (model, renderer). The entry holds the model itself, so its id cannot be
# reused by another model while the renderer is cached (a renderer draws only the model it was made for).
_RENDERERS: dict[tuple[int, int, int], tuple[object, object]] = {}


def _renderer(model, height: int, width: int):
    import mujoco

    key = (id(model), height, width)
    entry = _RENDERERS.get(key)
    if entry is None or entry[0] is not model:
        if len(_RENDERERS) >= 8:
            for _, old in _RENDERERS.values():
                old.close()
            _RENDERERS.clear()
        entry = (model, mujoco.Renderer(model, height, width))
        _RENDERERS[key] = entry
    return entry[1]


def render_rgb(model, data, camera: str | OrbitCamera, width: int = 640, height: int = 480) -> np.ndarray:
    """RGB image ``(height, width, 3)`` uint8 of the current state, from a named camera or an orbit camera."""
    import mujoco

    r = _renderer(model, height, width)
    if isinstance(camera, OrbitCamera):
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = camera.lookat
        cam.distance = camera.distance
        cam.azimuth = camera.azimuth
        cam.elevation = camera.elevation
        r.update_scene(data, camera=cam)
    else:
        r.update_scene(data, camera=camera)
    return r.render().copy()


def save_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an RGB uint8 (or 16-bit grey) image as PNG, creating the folder; returns the path."""
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)
    return path
