"""User meshes as objects: an OBJ, STL or PLY file in metres, decomposed into convex pieces with CoACD.

The decomposition is cached on disk (``$GRASP_OPT_CACHE`` or ``~/.cache/grasp-opt``), keyed by the file's
bytes, the scale and the CoACD settings, so the second load of a mesh is instant. Bad meshes get a clear
error: empty, not closed (mass and collision need a closed surface; pass ``mass`` and ``allow_open`` to
use one anyway), or an absurd size (which usually means millimetres: pass ``scale=0.001``).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

from sim.errors import ObjectError
from sim.objects import ObjectSpec, Primitive, finish_object

__all__ = ["cache_dir", "load_mesh_object"]

MIN_EXTENT_M, MAX_EXTENT_M = 0.01, 1.5
DEFAULT_DENSITY = 500.0  # kg/m^3


def cache_dir() -> Path:
    return Path(os.environ.get("GRASP_OPT_CACHE", Path.home() / ".cache" / "grasp-opt")) / "convex"


def load_mesh_object(
    path,
    scale: float = 1.0,
    mass: float | None = None,
    friction: float = 0.6,
    name: str = "object_0",
    threshold: float = 0.08,
    max_pieces: int = 16,
    allow_open: bool = False,
    rgba=(0.7, 0.6, 0.5, 1.0),
) -> ObjectSpec:
    """Load ``path`` (metres after ``scale``) as an object of convex pieces; ``mass`` in kg (default: from
    the mesh volume at 500 kg/m^3, clipped to 0.02 .. 1.0 kg). ``threshold`` is CoACD's concavity bound."""
    import trimesh

    path = Path(path)
    if path.suffix.lower() not in (".obj", ".stl", ".ply"):
        raise ObjectError(f"{path}: mesh files must be .obj, .stl or .ply; got {path.suffix!r}")
    if not path.is_file():
        raise ObjectError(f"{path}: no such mesh file")
    if not (np.isfinite(scale) and scale > 0):
        raise ObjectError(f"scale must be a positive number (metres per file unit); got {scale}")
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except Exception as exc:
        raise ObjectError(f"{path}: could not read the mesh: {exc}") from exc
    if mesh.is_empty or len(mesh.faces) == 0:
        raise ObjectError(f"{path}: the mesh is empty (no faces)")
    vertices = np.asarray(mesh.vertices, dtype=np.float64) * scale
    extent = float((vertices.max(0) - vertices.min(0)).max())
    if extent > MAX_EXTENT_M:
        mm = MIN_EXTENT_M <= extent / 1000 <= MAX_EXTENT_M
        hint = " It looks like millimetres: pass scale=0.001." if mm else ""
        raise ObjectError(f"{path}: the mesh is {extent:.3g} m across (largest allowed {MAX_EXTENT_M} m).{hint}")
    if extent < MIN_EXTENT_M:
        raise ObjectError(
            f"{path}: the mesh is {extent:.3g} m across (smallest allowed {MIN_EXTENT_M} m); is scale right?"
        )
    if not mesh.is_watertight and not allow_open:
        raise ObjectError(
            f"{path}: the mesh is not closed (not watertight), so it has no volume or inside. Repair it, or pass "
            "allow_open=True together with mass=... to decompose it anyway"
        )
    if not mesh.is_watertight and mass is None:
        raise ObjectError(f"{path}: an open mesh has no volume to derive a mass from: pass mass=... (kg)")
    if mass is not None and not (0 < mass <= 20):
        raise ObjectError(f"mass must be in (0, 20] kg; got {mass}")
    pieces = _decompose(path, vertices, np.asarray(mesh.faces), scale, threshold, max_pieces)
    if mass is None:
        mass = float(np.clip(abs(mesh.volume) * scale**3 * DEFAULT_DENSITY, 0.02, 1.0))
    parts = [Primitive("mesh", (), vertices=p) for p in pieces]
    return finish_object(name, f"mesh:{path.stem}", parts, mass=mass, friction=friction, rgba=rgba)


def _decompose(path: Path, vertices, faces, scale, threshold, max_pieces) -> list[np.ndarray]:
    key = hashlib.sha256(path.read_bytes() + f"{scale!r}|{threshold!r}|{max_pieces}".encode()).hexdigest()[:24]
    cache = cache_dir() / f"{key}.npz"
    if cache.is_file():
        with np.load(cache) as z:
            return [z[k] for k in sorted(z.files, key=lambda s: int(s[1:]))]
    import coacd

    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(vertices, faces), threshold=threshold, max_convex_hull=max_pieces, resolution=1000,
        mcts_nodes=10, mcts_iterations=60, mcts_max_depth=2, seed=0,
    )  # fmt: skip
    pieces = [np.asarray(v, dtype=np.float64) for v, _ in parts if len(v) >= 4]
    if not pieces:
        raise ObjectError(f"{path}: convex decomposition returned no usable piece")
    cache.parent.mkdir(parents=True, exist_ok=True)
    tmp = cache.with_suffix(".tmp.npz")
    np.savez(tmp, **{f"p{i}": p for i, p in enumerate(pieces)})
    tmp.replace(cache)
    return pieces
