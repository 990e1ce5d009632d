"""Offscreen rendering with MuJoCo on the CPU (EGL by default; set MUJOCO_GL to change) and PNG output."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = [
    "SIMULATOR_MODULES",
    "GLBackendError",
    "OrbitCamera",
    "import_mujoco",
    "render_rgb",
    "require_simulator",
    "save_png",
]

import os
import warnings
from dataclasses import dataclass

from sim.errors import SimError, SimulatorNotInstalledError, import_sim_package


class GLBackendError(SimError, RuntimeError):
    """MuJoCo could not render (or be imported) with the OpenGL backend that ``MUJOCO_GL`` selects."""


#: What each backend needs, for the first sentence of the fix.
_BACKEND_NEEDS = {
    "osmesa": "MUJOCO_GL=osmesa needs the OSMesa library: apt-get install libosmesa6, or use MUJOCO_GL=egl",
    "egl": "MUJOCO_GL=egl needs libEGL (a GPU driver's or Mesa's): apt-get install libegl1, or use MUJOCO_GL=osmesa",
}


def _gl_error(exc: BaseException, warned: list[str] | None = None) -> GLBackendError:
    first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    said = "".join(f"; {w.strip().splitlines()[0]}" for w in (warned or [])[:1] if w.strip())
    backend = os.environ.get("MUJOCO_GL", "(unset)")
    needs = f" {_BACKEND_NEEDS[backend]}." if backend in _BACKEND_NEEDS else ""
    return GLBackendError(
        f"MuJoCo cannot render with MUJOCO_GL={backend} ({type(exc).__name__}: {first}{said}).{needs} "
        "Try another backend: MUJOCO_GL=egl (GPU or Mesa EGL: "
        "apt-get install libegl1), MUJOCO_GL=osmesa (software, no display: apt-get install libosmesa6), or "
        "MUJOCO_GL=glfw with a display (DISPLAY set)"
    )


#: The packages every simulated scene and harness run needs (the sim extra's; trimesh and coacd are needed only
#: for user meshes, where :mod:`sim.mesh_objects` names the install).
SIMULATOR_MODULES = ("mujoco", "mink", "daqp")


def require_simulator(what: str = "the simulator") -> None:
    """Raise :class:`~sim.errors.SimulatorNotInstalledError` (naming ``pip install "grasp-opt[sim]"``) where a
    package of :data:`SIMULATOR_MODULES` is not installed. Imports each, so a failing GL backend of MuJoCo's
    surfaces here too (as :class:`GLBackendError`)."""
    import_mujoco(what)
    for name in SIMULATOR_MODULES[1:]:
        import_sim_package(name, what)


def import_mujoco(what: str = "the simulator"):
    """``import mujoco``, whose import already opens the ``MUJOCO_GL`` backend; a failure there becomes a
    :class:`GLBackendError` naming the backends to try, and a missing package a
    :class:`~sim.errors.SimulatorNotInstalledError` naming the install."""
    try:
        import mujoco
    except ModuleNotFoundError as exc:
        if exc.name != "mujoco":
            raise _gl_error(exc) from exc
        raise SimulatorNotInstalledError("mujoco", what) from exc
    except (ImportError, AttributeError, RuntimeError, OSError) as exc:  # what a missing GL library raises
        raise _gl_error(exc) from exc
    return mujoco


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


def _context_errors(mujoco) -> tuple[type[BaseException], ...]:
    """What creating a renderer raises without a usable GL context (an ImportError where PyOpenGL's platform
    contradicts ``MUJOCO_GL``; PyOpenGL's own errors for osmesa and egl: a missing library is a
    ``NullFunctionError``)."""
    errors: tuple[type[BaseException], ...] = (mujoco.FatalError, RuntimeError, AttributeError, OSError, ImportError)
    try:
        from OpenGL.error import Error as PyOpenGLError
    except ImportError:  # glfw alone needs no PyOpenGL
        return errors
    return (*errors, PyOpenGLError)


def _renderer(model, height: int, width: int):
    mujoco = import_mujoco()

    key = (id(model), height, width)
    entry = _RENDERERS.get(key)
    if entry is None or entry[0] is not model:
        if len(_RENDERERS) >= 8:
            for _, old in _RENDERERS.values():
                old.close()
            _RENDERERS.clear()
        with warnings.catch_warnings(record=True) as caught:  # glfw warns (GLFWError) before the failure
            warnings.simplefilter("always")
            try:
                entry = (model, mujoco.Renderer(model, height, width))
            except _context_errors(mujoco) as exc:  # no usable GL context
                raise _gl_error(exc, [str(w.message) for w in caught]) from exc
        for w in caught:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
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
