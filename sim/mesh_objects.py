"""User meshes as objects: an OBJ, STL or PLY file (metres after ``scale``), decomposed into convex pieces.

Meshes are read **by position**, as they are distributed: texture coordinates and normals are ignored (a
textured OBJ splits its vertices at the texture seams when read per corner; here the ``v``/``f`` lines are
read directly and vertices at the same position are merged). Then what is safely repairable is repaired
(:func:`load_mesh_geometry`): merged vertices, degenerate, duplicate and two-sided faces dropped, faces
re-oriented consistently and outward, and small holes (a boundary loop at most :data:`MAX_HOLE_FRACTION` of
the mesh's size) closed with a fan. A mesh that is still open after that is refused with the number of
boundary edges and holes and what to do; pass ``allow_open=True`` with ``mass`` to use it anyway.

The convex decomposition (CoACD) is slow for big meshes (its time grows with the face count), so it
reports progress (a message before with the face count and a time estimate, and the elapsed time after)
and is cached on disk in :func:`cache_dir` (``$GRASP_OPT_CACHE/convex`` or ``~/.cache/grasp-opt/convex``),
keyed by the file's bytes, the scale and the settings, so the second load of a mesh is instant.
"""

from __future__ import annotations

import hashlib
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sim.errors import ObjectError, import_sim_package
from sim.objects import ObjectSpec, Primitive, finish_object

__all__ = ["MeshGeometry", "cache_dir", "load_mesh_geometry", "load_mesh_object"]

MIN_EXTENT_M, MAX_EXTENT_M = 0.01, 1.5
DEFAULT_DENSITY = 500.0  # kg/m^3
#: A hole is "small" (closed automatically) when its boundary loop's bounding-box diagonal is at most this
#: fraction of the mesh's largest extent: scan holes are; the open top of a cup or a missing box side is not.
MAX_HOLE_FRACTION = 0.2
#: Vertices closer than this fraction of the mesh's largest extent are one vertex (scans duplicate seam
#: vertices exactly or to float precision).
MERGE_FRACTION = 1e-7
#: CoACD seconds per face with the settings below, typical and worst case (a large household scan), for the
#: estimate printed before a decomposition.
COACD_SECONDS_PER_FACE = 0.0006
COACD_WORST_SECONDS_PER_FACE = 0.0065
CACHE_VERSION = "v4"  # bump when the repair pipeline changes what is decomposed


def cache_dir() -> Path:
    """Where decompositions are cached: ``$GRASP_OPT_CACHE/convex`` or ``~/.cache/grasp-opt/convex``."""
    return Path(os.environ.get("GRASP_OPT_CACHE", Path.home() / ".cache" / "grasp-opt")) / "convex"


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


@dataclass
class MeshGeometry:
    """A mesh read by position and repaired; ``vertices`` (n, 3) in metres (after ``scale``), ``faces`` (m, 3)."""

    vertices: np.ndarray
    faces: np.ndarray
    repairs: dict[str, int] = field(default_factory=dict)  # what was repaired, with counts
    boundary_edges: int = 0  # edges used by one face after repair (0: closed)
    holes: int = 0  # boundary loops left open
    largest_hole_fraction: float = 0.0  # the largest open loop's size over the mesh's extent
    non_manifold_edges: int = 0  # edges used by more than two faces
    orientable: bool = True  # faces could be wound consistently

    @property
    def closed(self) -> bool:
        return self.boundary_edges == 0

    @property
    def extent(self) -> float:
        return float((self.vertices.max(0) - self.vertices.min(0)).max())

    def volume(self) -> float:
        """Enclosed volume (m^3) by the divergence theorem; meaningful for a closed, oriented mesh."""
        v = self.vertices[self.faces]
        return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)

    def summary(self) -> str:
        done = ", ".join(f"{k.replace('_', ' ')}: {v}" for k, v in self.repairs.items() if v) or "nothing to repair"
        return f"{len(self.faces)} faces, {len(self.vertices)} vertices; repaired ({done})"


# ---------------------------------------------------------------------------------------------- reading
def _read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The ``v`` positions and ``f`` faces (fan-triangulated) of an OBJ; vt/vn/materials are ignored."""
    verts: list[list[float]] = []
    faces: list[tuple[int, int, int]] = []
    with open(path, encoding="utf-8", errors="replace") as fh:
        for lineno, line in enumerate(fh, 1):
            head = line.split(maxsplit=1)[0] if line.strip() else ""  # OBJ separates by any whitespace (tabs too)
            if head == "v":
                tok = line.split()
                try:
                    verts.append([float(t) for t in tok[1:4]])
                except ValueError as exc:
                    raise ObjectError(f"{path}: line {lineno}: a vertex is not numeric: {line.strip()[:60]!r}") from exc
                if len(verts[-1]) != 3:
                    raise ObjectError(f"{path}: line {lineno}: a vertex needs x y z: {line.strip()[:60]!r}")
            elif head == "f":
                idx = []
                for t in line.split()[1:]:
                    try:
                        i = int(t.split("/")[0])
                    except ValueError as exc:
                        raise ObjectError(f"{path}: line {lineno}: bad face index {t!r}") from exc
                    idx.append(i - 1 if i > 0 else len(verts) + i)
                faces.extend((idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1))
    V = np.asarray(verts, dtype=np.float64).reshape(-1, 3)
    F = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(F) and (F.min() < 0 or F.max() >= len(V)):
        raise ObjectError(f"{path}: a face refers to vertex {int(F.max()) + 1}, but the file has {len(V)} vertices")
    return V, F


def _read_any(path: Path) -> tuple[np.ndarray, np.ndarray]:
    if path.suffix.lower() == ".obj":
        return _read_obj(path)
    trimesh = import_sim_package("trimesh", f"reading {path.name}")

    try:  # process=False: the file's own vertices; merging by position is done below
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as exc:
        raise ObjectError(f"{path}: could not read the mesh: {exc}") from exc
    faces = getattr(mesh, "faces", None)
    if faces is None or len(faces) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    V, F = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64)
    if F.min() < 0 or F.max() >= len(V):  # trimesh keeps the file's indices with process=False
        bad = int(F.min()) if F.min() < 0 else int(F.max())
        raise ObjectError(
            f"{path}: a face refers to vertex index {bad}, but the file has {len(V)} vertices (0 to {len(V) - 1}): "
            "the file is corrupt; re-export it from the mesh editor"
        )
    return V, F


# ---------------------------------------------------------------------------------------------- repair
def _edges(F: np.ndarray):
    """Directed edges (3m, 2), their face, the undirected edge id of each, and each undirected edge's count."""
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(len(F)), 3)
    key = np.sort(directed, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return directed, face, inv.reshape(-1), counts


def _drop_duplicates(F: np.ndarray) -> tuple[np.ndarray, int, int]:
    """``F`` with each triangle (three vertices in any order) at most once; returns the faces, the number of
    duplicate copies dropped, and the number of faces dropped as two-sided sheets.

    A triangle present more than once is kept once when that leaves its edges shared by two faces each, as
    on a surface. When it does not (a scan's pocket collapsed to one triangle wound both ways when its
    vertices were merged: kept once it would be a flap with two boundary edges and a third edge shared by
    three faces), it is a two-sided sheet of no volume, and every copy is dropped."""
    _, first, copies = np.unique(np.sort(F, axis=1), axis=0, return_index=True, return_counts=True)
    unique = F[first]
    _, _, inv, counts = _edges(unique)
    others = counts[inv].reshape(3, -1).T - 1  # per unique face and edge: the other faces on that edge
    bad_if_kept = (others != 1).sum(axis=1)  # edges left on one face or on more than two
    bad_if_dropped = ((others != 0) & (others != 2)).sum(axis=1)
    sheet = (copies > 1) & (bad_if_dropped < bad_if_kept)
    keep = np.sort(first[~sheet])
    return F[keep], int((copies[~sheet] - 1).sum()), int(copies[sheet].sum())


def _orient(F: np.ndarray) -> tuple[np.ndarray, int, bool]:
    """Faces wound consistently across every edge shared by exactly two faces (BFS over each component).

    Returns the faces, the number flipped, and whether every component could be oriented."""
    if len(F) == 0:
        return F, 0, True
    directed, face, inv, counts = _edges(F)
    order = np.argsort(inv, kind="stable")
    manifold = counts[inv[order]] == 2
    pairs = order[manifold].reshape(-1, 2)  # the two directed edges of each two-face edge
    f1, f2 = face[pairs[:, 0]], face[pairs[:, 1]]
    same = directed[pairs[:, 0], 0] == directed[pairs[:, 1], 0]  # both faces run the edge the same way
    nbr: list[list[tuple[int, bool]]] = [[] for _ in range(len(F))]
    for a, b, s in zip(f1.tolist(), f2.tolist(), same.tolist(), strict=True):
        nbr[a].append((b, s))
        nbr[b].append((a, s))
    flip = np.full(len(F), -1, dtype=np.int8)
    ok = True
    for start in range(len(F)):
        if flip[start] >= 0:
            continue
        flip[start] = 0
        stack = [start]
        while stack:
            f = stack.pop()
            for g, s in nbr[f]:
                want = flip[f] ^ int(s)
                if flip[g] < 0:
                    flip[g] = want
                    stack.append(g)
                elif flip[g] != want:
                    ok = False
    F = F.copy()
    F[flip == 1] = F[flip == 1][:, ::-1]
    return F, int((flip == 1).sum()), ok


def _components(F: np.ndarray, n_vertices: int) -> np.ndarray:
    """Connected component label of each face (faces sharing a vertex are connected)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    rows = np.repeat(np.arange(len(F)), 3)
    adj = coo_matrix((np.ones(len(rows)), (rows, F.reshape(-1) + len(F))), shape=(len(F) + n_vertices,) * 2)
    _, labels = connected_components(adj, directed=False)
    return labels[: len(F)]


def _outward(V: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Each component turned outward (positive signed volume), except a cavity: a component inside an odd number of
    the others (a hollow part's inner shell), which is turned inward, so that its volume is taken off. Returns the
    faces, how many components were turned and how many are cavities."""
    if len(F) == 0:
        return F, 0, 0
    labels = _components(F, len(V))
    v = V[F]
    signed = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2]))
    comps = np.unique(labels)
    sign = {c: 1.0 if signed[labels == c].sum() >= 0 else -1.0 for c in comps}
    cavity = {c: False for c in comps}
    if len(comps) > 1:
        corners = {c: V[F[labels == c]].reshape(-1, 3) for c in comps}
        lo = {c: p.min(0) for c, p in corners.items()}
        hi = {c: p.max(0) for c, p in corners.items()}
        for c in comps:
            q = V[F[labels == c][0, 0]]
            around = 0
            for d in comps:
                if d == c or np.any(lo[c] < lo[d]) or np.any(hi[c] > hi[d]):  # c's box must lie in d's
                    continue
                around += abs(_winding_number(v[labels == d], q)) > 0.5
            cavity[c] = around % 2 == 1
    F = F.copy()
    turned = 0
    for c in comps:
        want = -1.0 if cavity[c] else 1.0
        if sign[c] != want:
            sel = labels == c
            F[sel] = F[sel][:, ::-1]
            turned += 1
    return F, turned, int(sum(cavity.values()))


def _winding_number(triangles: np.ndarray, q: np.ndarray) -> float:
    """The winding number of the triangles ``(M, 3, 3)`` (a closed surface: about 1 inside, 0 outside, its sign the
    surface's orientation) about the point ``q``, from their solid angles (Van Oosterom and Strackee)."""
    a, b, c = (triangles[:, k] - q for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    num = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", a, c) * lb
    den += np.einsum("ij,ij->i", b, c) * la
    return float(2.0 * np.arctan2(num, den).sum() / (4.0 * np.pi))


def _boundary_loops(F: np.ndarray) -> list[list[int]]:
    """Simple boundary loops (vertex lists, in the direction the faces run them); pinched ones are left out."""
    directed, _, inv, counts = _edges(F)
    bnd = directed[counts[inv] == 1]
    nxt: dict[int, list[int]] = {}
    for a, b in bnd.tolist():
        nxt.setdefault(a, []).append(b)
    loops, used = [], set()
    for a, b in bnd.tolist():
        if (a, b) in used or len(nxt[a]) != 1:
            continue
        loop, cur, ok = [a], b, True
        used.add((a, b))
        while cur != a:
            outs = nxt.get(cur, [])
            if len(outs) != 1 or (cur, outs[0]) in used:
                ok = False  # a pinched or broken loop: not filled
                break
            loop.append(cur)
            used.add((cur, outs[0]))
            cur = outs[0]
        if ok:
            loops.append(loop)
    return loops


def load_mesh_geometry(path, scale: float = 1.0) -> MeshGeometry:
    """Read ``path`` by position (texture coordinates and normals ignored), scale it to metres, and repair it.

    Repairs: vertices at one position merged; degenerate faces (a repeated vertex, or zero area) and
    duplicate faces (the same three vertices in any order) dropped, or every copy where the triangle is a
    two-sided sheet rather than part of a surface (see :func:`_drop_duplicates`); unused vertices dropped;
    faces wound consistently and outward, a closed inner shell (a hollow part's cavity) inward; holes up to
    :data:`MAX_HOLE_FRACTION` of the mesh's size closed. Raises :class:`ObjectError` for an unreadable or empty
    file; an open mesh is returned with ``closed`` False.
    """
    path = Path(path)
    V, F = _read_any(path)
    if len(F) == 0 or len(V) == 0:
        raise ObjectError(f"{path}: the mesh is empty (no faces)")
    if not np.all(np.isfinite(V)):
        raise ObjectError(f"{path}: the mesh has NaN or infinite vertex coordinates")
    V = V * scale
    repairs: dict[str, int] = {}
    extent = float((V.max(0) - V.min(0)).max())
    tol = max(extent * MERGE_FRACTION, 1e-12)
    _, first, inv = np.unique(np.round(V / tol).astype(np.int64), axis=0, return_index=True, return_inverse=True)
    repairs["merged_vertices"] = len(V) - len(first)
    V, F = V[first], inv.reshape(-1)[F]
    area2 = np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    degenerate = (F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 0] == F[:, 2]) | (area2 <= (tol * extent))
    repairs["degenerate_faces"] = int(degenerate.sum())
    F = F[~degenerate]
    F, repairs["duplicate_faces"], repairs["two_sided_faces"] = _drop_duplicates(F)
    if len(F) == 0:
        raise ObjectError(f"{path}: the mesh has no face of non-zero area")
    used = np.unique(F)
    repairs["unused_vertices"] = len(V) - len(used)
    remap = np.full(len(V), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    V, F = V[used], remap[F]
    F, repairs["reoriented_faces"], orientable = _orient(F)
    loops = _boundary_loops(F)
    new_faces, filled = [], 0
    for loop in loops:
        pts = V[loop]
        if np.linalg.norm(pts.max(0) - pts.min(0)) <= MAX_HOLE_FRACTION * extent:
            c = len(V)  # the index of a new vertex at the loop's centroid; faces run each edge backwards
            V = np.vstack([V, pts.mean(0)])
            new_faces += [(b, a, c) for a, b in zip(loop, loop[1:] + loop[:1], strict=True)]
            filled += 1
    if new_faces:
        F = np.vstack([F, np.asarray(new_faces, dtype=np.int64)])
    repairs["filled_holes"] = filled
    F, flipped, repairs["cavities"] = _outward(V, F)
    repairs["inverted_components"] = flipped
    directed, _, inv_e, counts = _edges(F)
    bnd = directed[counts[inv_e] == 1]
    holes, largest = 0, 0.0
    if len(bnd):  # each connected set of boundary edges is one hole
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        ids, local = np.unique(bnd, return_inverse=True)
        local = local.reshape(-1, 2)
        adj = coo_matrix((np.ones(len(local)), (local[:, 0], local[:, 1])), shape=(len(ids), len(ids)))
        holes, labels = connected_components(adj, directed=False)
        for h in range(holes):
            pts = V[ids[labels == h]]
            largest = max(largest, float(np.linalg.norm(pts.max(0) - pts.min(0)) / extent))
    return MeshGeometry(
        vertices=V,
        faces=F,
        repairs=repairs,
        boundary_edges=len(bnd),
        holes=int(holes),
        largest_hole_fraction=largest,
        non_manifold_edges=int((counts > 2).sum()),
        orientable=orientable,
    )


# ---------------------------------------------------------------------------------------------- objects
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
    progress: Callable[[str], None] | None = _stderr,
    coacd_log_level: str = "error",
) -> ObjectSpec:
    """Load ``path`` (metres after ``scale``) as an object of convex pieces.

    ``mass`` (kg) overrides the default, which is the repaired mesh's volume at 500 kg/m^3 clipped to
    0.02 .. 1.0 kg (for a mesh that stays non-manifold or non-orientable after repair, the volume of the
    convex pieces is used instead). ``threshold`` is CoACD's concavity bound and ``max_pieces`` its hull
    limit. ``progress`` receives the messages about the repair, the decomposition and the cache (default:
    printed to stderr; ``None`` for silence); ``coacd_log_level="info"`` also shows CoACD's own log (it has no
    progress callback).
    """
    path = Path(path)
    say = progress or (lambda _msg: None)
    if path.suffix.lower() not in (".obj", ".stl", ".ply"):
        raise ObjectError(f"{path}: mesh files must be .obj, .stl or .ply; got {path.suffix!r}")
    if not path.is_file():
        raise ObjectError(f"{path}: no such mesh file")
    if (
        isinstance(scale, bool)
        or not isinstance(scale, int | float | np.number)
        or not (np.isfinite(scale) and scale > 0)
    ):
        raise ObjectError(f"scale must be a positive number (metres per file unit, e.g. 0.001 for mm); got {scale!r}")
    if mass is not None and (
        isinstance(mass, bool)
        or not isinstance(mass, int | float | np.number)
        or not (np.isfinite(mass) and 0 < mass <= 20)
    ):
        raise ObjectError(f"mass must be in (0, 20] kg (a number), or None for the default; got {mass!r}")
    geo = load_mesh_geometry(path, scale)
    extent = geo.extent
    if extent > MAX_EXTENT_M:
        units = [
            f"{unit} (scale={scale * factor:g}: {extent * factor:.3g} m across)"
            for unit, factor in (("centimetres", 0.01), ("millimetres", 0.001))
            if MIN_EXTENT_M <= extent * factor <= MAX_EXTENT_M
        ]
        hint = f" It looks like {' or '.join(units)}." if units else ""
        raise ObjectError(f"{path}: the mesh is {extent:.3g} m across (largest allowed {MAX_EXTENT_M} m).{hint}")
    if extent < MIN_EXTENT_M:
        raise ObjectError(
            f"{path}: the mesh is {extent:.3g} m across (smallest allowed {MIN_EXTENT_M} m); is scale right?"
        )
    if not geo.closed and not allow_open:
        raise ObjectError(
            f"{path}: the mesh is open: {geo.boundary_edges} boundary edges in {geo.holes} hole(s) remain after "
            f"repair (the largest {geo.largest_hole_fraction:.0%} of the mesh's size; holes up to "
            f"{MAX_HOLE_FRACTION:.0%} are closed automatically), so it has no volume or inside. Close it in a mesh "
            "editor (MeshLab: Filters > Remeshing > Close Holes; Blender: Fill), or pass allow_open=True together "
            "with mass=... (kg) to decompose it anyway"
        )
    if not geo.closed and mass is None:
        raise ObjectError(f"{path}: an open mesh has no volume to derive a mass from: pass mass=... (kg)")
    say(f"{path.name}: {geo.summary()}")
    sound = geo.closed and geo.orientable and geo.non_manifold_edges == 0
    if not sound:
        say(
            f"{path.name}: after repair {geo.non_manifold_edges} edge(s) are shared by more than two faces"
            f"{'' if geo.orientable else ' and the faces cannot be wound consistently'}; CoACD remeshes it before "
            "decomposing, and the mass comes from the convex pieces"
        )
    pieces = _decompose(path, geo, scale, threshold, max_pieces, not sound, say, coacd_log_level)
    parts = [Primitive("mesh", (), vertices=p) for p in pieces]
    if mass is None:
        volume = abs(geo.volume()) if sound else sum(p.volume() for p in parts)
        mass = float(np.clip(volume * DEFAULT_DENSITY, 0.02, 1.0))
    return finish_object(name, f"mesh:{path.stem}", parts, mass=mass, friction=friction, rgba=rgba)


def _decompose(path: Path, geo: MeshGeometry, scale, threshold, max_pieces, remesh, say, log_level) -> list:
    settings = f"{CACHE_VERSION}|{scale!r}|{threshold!r}|{max_pieces}"
    key = hashlib.sha256(path.read_bytes() + settings.encode()).hexdigest()[:24]
    cache = cache_dir() / f"{key}.npz"
    if cache.is_file():
        with np.load(cache) as z:
            pieces = [z[k] for k in sorted(z.files, key=lambda s: int(s[1:]))]
        say(f"{path.name}: {len(pieces)} convex pieces from the cache {cache}")
        return pieces
    coacd = import_sim_package("coacd", f"the convex decomposition of {path.name}")

    n = len(geo.faces)
    say(
        f"{path.name}: convex decomposition of {n} faces with CoACD (at most {max_pieces} pieces); expect about "
        f"{max(1.0, n * COACD_SECONDS_PER_FACE):.0f} s, up to {max(1.0, n * COACD_WORST_SECONDS_PER_FACE):.0f} s "
        f"for a scan with many concavities; done once: the result is cached in {cache.parent}"
    )
    coacd.set_log_level(log_level)
    t0 = time.perf_counter()
    parts = coacd.run_coacd(
        coacd.Mesh(geo.vertices, geo.faces),
        threshold=threshold,
        max_convex_hull=max_pieces,
        preprocess_mode="on" if remesh else "auto",
        resolution=1000,
        mcts_nodes=10,
        mcts_iterations=60,
        mcts_max_depth=2,
        seed=0,
    )
    pieces = [np.asarray(v, dtype=np.float64) for v, _ in parts if len(v) >= 4]
    if not pieces:
        raise ObjectError(f"{path}: convex decomposition returned no usable piece")
    cache.parent.mkdir(parents=True, exist_ok=True)
    tmp = cache.with_suffix(".tmp.npz")
    np.savez(tmp, **{f"p{i}": p for i, p in enumerate(pieces)})
    tmp.replace(cache)
    say(f"{path.name}: {len(pieces)} convex pieces in {time.perf_counter() - t0:.1f} s; cached as {cache}")
    return pieces
