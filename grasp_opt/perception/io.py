"""Observation files: point clouds, depth images and camera calibration.

Supported files (every parse error raises :class:`ObservationError` naming the file):

* point clouds: ``.ply`` (ascii, binary little/big endian) and ``.pcd`` (``DATA ascii``, ``binary`` and
  ``binary_compressed``, the LZF-compressed form PCL writes by default); coordinates in metres;
* ``.npz`` as written by :meth:`Observation.save` (points in the world frame, or depth + K + pose);
* depth images: ``.npy`` (``(H, W)`` or ``(H, W, 1)``; float metres or integer millimetres) and 16-bit
  ``.png`` in millimetres;
* calibration, recognised by content: intrinsics ``K`` (:func:`read_intrinsics`: numbers, JSON, autolab_core
  ``.intr``, ROS CameraInfo and camera_calibration YAML, OpenCV YAML, Open3D JSON) and the camera pose
  ``transform_camera_to_world`` (:func:`read_camera_pose`: numbers, JSON, Open3D, autolab_core ``.tf``).

**Which frame a point file is in** (PLY and PCD carry no frame of their own): a point file is in the
**camera frame** when you pass ``transform_camera_to_world`` (the points are moved to the world frame by it;
OpenCV camera axes: x right, y down, z forward), and in the **world frame** when you pass
``frame="world"``. A point file with neither is refused, since a camera-frame cloud taken for a world-frame
one plans "successfully" on a scene that is not there. ``frame="camera"`` without a pose is refused too.
"""

from __future__ import annotations

import itertools
import json
import re
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from grasp_opt.errors import ObservationError

__all__ = [
    "CameraPoseFile",
    "IntrinsicsFile",
    "calibration_inputs",
    "check_calibrated_size",
    "drop_nan_rows",
    "load_depth",
    "load_intrinsics",
    "load_transform_camera_to_world",
    "note_calibration",
    "lzf_compress",
    "lzf_decompress",
    "read_camera_pose",
    "read_intrinsics",
    "read_pcd",
    "read_ply",
    "write_pcd",
    "write_ply",
]

_PLY_TYPES = {
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8", "uchar": "u1", "uint8": "u1",
    "char": "i1", "int8": "i1", "ushort": "u2", "uint16": "u2", "short": "i2", "int16": "i2",
    "uint": "u4", "uint32": "u4", "int": "i4", "int32": "i4",
}  # fmt: skip
_PCD_KINDS = {"F": "f", "U": "u", "I": "i"}
FRAMES = ("camera", "world")


# ---------------------------------------------------------------------------------------------- LZF
def lzf_decompress(data: bytes, size_out: int) -> bytes:
    """Decompress an LZF stream (liblzf's format, as in PCD ``binary_compressed``) of ``size_out`` bytes.

    A control byte ``c < 32`` starts a literal run of ``c + 1`` bytes; otherwise ``c >> 5`` is the match
    length minus 2 (7 means: add the next byte) and the low 5 bits with the following byte are the
    back-reference distance minus 1. Raises ``ValueError`` on a corrupt or short stream.
    """
    src = memoryview(data)
    out = bytearray()
    i, n = 0, len(src)
    while i < n:
        ctrl = src[i]
        i += 1
        if ctrl < 32:
            run = ctrl + 1
            if i + run > n:
                raise ValueError(f"LZF literal run of {run} bytes at input byte {i - 1} passes the end of the data")
            out += src[i : i + run]
            i += run
            continue
        length = ctrl >> 5
        if length == 7:
            if i >= n:
                raise ValueError("LZF stream ends inside a back-reference")
            length += src[i]
            i += 1
        if i >= n:
            raise ValueError("LZF stream ends inside a back-reference")
        dist = ((ctrl & 0x1F) << 8) + src[i] + 1
        i += 1
        length += 2
        start = len(out) - dist
        if start < 0:
            raise ValueError(f"LZF back-reference {dist} bytes back reaches before the start of the output")
        if dist >= length:
            out += out[start : start + length]
        else:  # overlapping copy: the pattern of the last `dist` bytes repeats
            pattern = bytes(out[start:])
            out += (pattern * (length // dist + 1))[:length]
        if len(out) > size_out:
            break
    if len(out) != size_out:
        raise ValueError(f"LZF data decompresses to {len(out)} bytes, the header says {size_out}")
    return bytes(out)


def lzf_compress(data: bytes) -> bytes:
    """Compress ``data`` into an LZF stream that :func:`lzf_decompress` (and liblzf) reads.

    A small greedy compressor (3-byte hash, distances up to 8192, matches up to 264 bytes), written for
    :func:`write_pcd`'s ``binary_compressed`` files; it favours clarity over speed (pure Python).
    """
    data = bytes(data)
    n = len(data)
    out = bytearray()
    lit = bytearray()
    last: dict[bytes, int] = {}

    def flush() -> None:
        for k in range(0, len(lit), 32):
            chunk = lit[k : k + 32]
            out.append(len(chunk) - 1)
            out.extend(chunk)
        lit.clear()

    i = 0
    while i < n:
        if i + 3 <= n:
            key = data[i : i + 3]
            j = last.get(key)
            last[key] = i
            if j is not None and 0 < i - j <= 8192:
                length = 3
                limit = min(264, n - i)
                while length < limit and data[j + length] == data[i + length]:
                    length += 1
                flush()
                dist = i - j - 1
                enc = length - 2
                if enc < 7:
                    out.append((enc << 5) | (dist >> 8))
                else:
                    out.append((7 << 5) | (dist >> 8))
                    out.append(enc - 7)
                out.append(dist & 0xFF)
                for k in range(i + 1, min(i + length, n - 2)):
                    last[data[k : k + 3]] = k
                i += length
                continue
        lit.append(data[i])
        i += 1
    flush()
    return bytes(out)


# ---------------------------------------------------------------------------------------------- PLY
def read_ply(path) -> np.ndarray:
    """The vertex x, y, z of a PLY file as ``(N, 3)`` float64, in the file's own frame and units."""
    path = Path(path)
    try:
        return _read_ply(path)
    except ObservationError:
        raise
    except (ValueError, KeyError, IndexError, UnicodeDecodeError, struct.error, OverflowError, MemoryError) as exc:
        raise ObservationError(f"{path}: could not parse the PLY file ({type(exc).__name__}: {exc})") from exc


def _read_ply(path: Path) -> np.ndarray:
    with open(path, "rb") as fh:
        if fh.readline().strip() != b"ply":
            raise ObservationError(f"{path}: not a PLY file (first line is not 'ply')")
        fmt, props, n = None, [], 0
        before: list[list] = []  # the elements declared before 'vertex': [name, count, scalar types, has a list]
        current = None  # the element whose properties the header is declaring: "vertex", "before" or None
        while True:
            line = fh.readline()
            if not line:
                raise ObservationError(f"{path}: PLY header has no 'end_header'")
            tok = line.decode("ascii", "replace").split()
            if not tok:
                continue
            if tok[0] == "format":
                fmt = tok[1]
            elif tok[0] == "element":
                if len(tok) < 3:
                    raise ObservationError(f"{path}: malformed PLY element line {line.strip()[:80]!r}")
                if tok[1] == "vertex":
                    current, n = "vertex", int(tok[2])
                elif current is None or current == "before":  # an element the file stores before the vertices
                    current = "before"
                    before.append([tok[1], int(tok[2]), [], False])
                else:
                    current = "after"  # stored after the vertices: never read
            elif tok[0] == "property" and current == "vertex":
                if tok[1] == "list":
                    raise ObservationError(f"{path}: list properties on vertices are not supported")
                if tok[1] not in _PLY_TYPES:
                    raise ObservationError(f"{path}: unknown PLY property type {tok[1]!r}")
                props.append((tok[2], _PLY_TYPES[tok[1]]))
            elif tok[0] == "property" and current == "before":
                if tok[1] == "list":
                    before[-1][3] = True
                elif tok[1] in _PLY_TYPES:
                    before[-1][2].append(_PLY_TYPES[tok[1]])
                else:
                    raise ObservationError(f"{path}: unknown PLY property type {tok[1]!r}")
            elif tok[0] == "end_header":
                break
        names = [p[0] for p in props]
        if not {"x", "y", "z"} <= set(names):
            raise ObservationError(f"{path}: PLY vertices lack x, y, z properties (have {names})")
        if n <= 0:
            raise ObservationError(f"{path}: the PLY file has no vertices (element vertex {n})")
        if fmt == "ascii":
            for _name, count, _types, _listed in before:  # one line per item of each earlier element
                for _ in range(count):
                    if not fh.readline():
                        raise ObservationError(f"{path}: truncated: the file ends before its vertices")
            head = list(itertools.islice(iter(fh.readline, b""), n))  # stops at the end of the file, whatever n says
            try:  # the fast path; the loop below names the bad vertex when it fails
                data = np.array(b" ".join(head).split(), dtype=np.float64)
                if data.size == n * len(names) and all(head):
                    return data.reshape(n, len(names))[:, [names.index(c) for c in "xyz"]]
            except ValueError:
                pass
            rows = []
            for k in range(n):
                line = head[k] if k < len(head) else b""
                if not line:
                    raise ObservationError(f"{path}: truncated: the header says {n} vertices, the file has {k}")
                tok = line.split()
                if len(tok) < len(names):
                    raise ObservationError(
                        f"{path}: vertex {k} has {len(tok)} values, the header declares {len(names)} properties"
                    )
                try:
                    rows.append([float(tok[names.index(c)]) for c in "xyz"])
                except ValueError as exc:
                    raise ObservationError(f"{path}: vertex {k} is not numeric: {line[:80]!r}") from exc
            return np.asarray(rows, dtype=np.float64)
        if fmt not in ("binary_little_endian", "binary_big_endian"):
            raise ObservationError(f"{path}: unknown PLY format {fmt!r}")
        end = "<" if fmt == "binary_little_endian" else ">"
        for name, count, types, listed in before:  # the earlier elements' bytes come first: skip them
            if listed:
                raise ObservationError(
                    f"{path}: the element {name!r} stored before the vertices has list properties, which this "
                    "reader cannot skip in a binary file; save the cloud with its vertices first (or as ASCII)"
                )
            size = int(sum(np.dtype(t).itemsize for t in types)) * count
            if len(fh.read(size)) < size:
                raise ObservationError(f"{path}: truncated: the file ends before its vertices")
        dtype = np.dtype([(nm, end + t) for nm, t in props])
        raw = fh.read(dtype.itemsize * n)
        if len(raw) < dtype.itemsize * n:
            raise ObservationError(
                f"{path}: truncated: the header says {n} vertices ({dtype.itemsize * n} bytes), the file holds "
                f"{len(raw)} bytes of vertex data"
            )
        data = np.frombuffer(raw, dtype=dtype, count=n)
        return np.stack([data[c].astype(np.float64) for c in "xyz"], axis=1)


def write_ply(points: np.ndarray, path, binary: bool = True) -> Path:
    """Write ``(N, 3)`` points (x y z as float32) to a PLY file."""
    pts = np.asarray(points, dtype="<f4")
    header = (
        f"ply\nformat {'binary_little_endian' if binary else 'ascii'} 1.0\nelement vertex {len(pts)}\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n"
    )
    with open(path, "wb") as fh:
        fh.write(header.encode())
        if binary:
            fh.write(pts.tobytes())
        else:
            np.savetxt(fh, pts, fmt="%.6f")
    return Path(path)


# ---------------------------------------------------------------------------------------------- PCD
def read_pcd(path) -> np.ndarray:
    """The x, y, z fields of a PCD file (``DATA ascii``, ``binary`` or ``binary_compressed``) as ``(N, 3)``
    float64, in the file's own frame and units. NaN rows (holes of an organised cloud) are kept."""
    path = Path(path)
    try:
        return _read_pcd(path)
    except ObservationError:
        raise
    except (ValueError, KeyError, IndexError, UnicodeDecodeError, struct.error, OverflowError, MemoryError) as exc:
        raise ObservationError(f"{path}: could not parse the PCD file ({type(exc).__name__}: {exc})") from exc


def _read_pcd(path: Path) -> np.ndarray:
    with open(path, "rb") as fh:
        header: dict[str, list[str]] = {}
        while True:
            line = fh.readline()
            if not line:
                raise ObservationError(f"{path}: PCD header has no DATA line (is this a PCD file?)")
            tok = line.decode("ascii", "replace").split()
            if not tok or tok[0].startswith("#"):
                continue
            header[tok[0].upper()] = tok[1:]
            if tok[0].upper() == "DATA":
                break
        body = fh.read()
    fields = header.get("FIELDS", [])
    if not {"x", "y", "z"} <= set(fields):
        raise ObservationError(f"{path}: PCD lacks x, y, z fields (has {fields})")
    counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
    if len(counts) != len(fields):
        raise ObservationError(f"{path}: PCD COUNT has {len(counts)} entries for {len(fields)} FIELDS")
    if "POINTS" in header:
        n = int(header["POINTS"][0])
    elif "WIDTH" in header and "HEIGHT" in header:
        n = int(header["WIDTH"][0]) * int(header["HEIGHT"][0])
    else:
        raise ObservationError(f"{path}: PCD header has neither POINTS nor WIDTH and HEIGHT")
    if n == 0:
        raise ObservationError(f"{path}: the PCD file holds no points (POINTS 0)")
    mode = header["DATA"][0].lower() if header["DATA"] else ""
    offsets = np.cumsum([0, *counts])
    xyz_cols = [int(offsets[fields.index(c)]) for c in "xyz"]
    if mode == "ascii":
        lines = body.decode("ascii", "replace").splitlines()
        lines = [ln for ln in lines if ln.strip()]
        if len(lines) < n:
            raise ObservationError(f"{path}: truncated: the header says {n} points, the file has {len(lines)} rows")
        try:  # the fast path; the loop below names the bad row when it fails
            data = np.array(" ".join(lines[:n]).split(), dtype=np.float64)
            if data.size == n * offsets[-1]:
                return data.reshape(n, offsets[-1])[:, xyz_cols]
        except ValueError:
            pass
        out = np.empty((n, 3))
        for k, ln in enumerate(lines[:n]):
            tok = ln.split()
            if len(tok) < offsets[-1]:
                raise ObservationError(f"{path}: row {k} has {len(tok)} values, the header declares {offsets[-1]}")
            try:
                out[k] = [float(tok[c]) for c in xyz_cols]
            except ValueError as exc:
                raise ObservationError(f"{path}: row {k} is not numeric: {ln[:80]!r}") from exc
        return out
    if mode not in ("binary", "binary_compressed"):
        raise ObservationError(f"{path}: PCD DATA {mode!r} is not supported (use ascii, binary or binary_compressed)")
    sizes, types = header.get("SIZE"), header.get("TYPE")
    if sizes is None or types is None or len(sizes) != len(fields) or len(types) != len(fields):
        raise ObservationError(f"{path}: a binary PCD needs SIZE and TYPE entries for each of its {len(fields)} FIELDS")
    for t, s in zip(types, sizes, strict=True):
        if t.upper() not in _PCD_KINDS or int(s) not in (1, 2, 4, 8):
            raise ObservationError(f"{path}: PCD field type {t}{s} is not a valid TYPE/SIZE pair")
    field_dtypes = [np.dtype(f"<{_PCD_KINDS[t.upper()]}{s}") for t, s in zip(types, sizes, strict=True)]
    if mode == "binary":
        dtype = np.dtype(
            [
                (f"f{i}", dt, (c,)) if c > 1 else (f"f{i}", dt)
                for i, (dt, c) in enumerate(zip(field_dtypes, counts, strict=True))
            ]
        )
        if len(body) < dtype.itemsize * n:
            raise ObservationError(
                f"{path}: truncated: the header says {n} points ({dtype.itemsize * n} bytes), the file holds "
                f"{len(body)} bytes of data"
            )
        data = np.frombuffer(body, dtype=dtype, count=n)
        cols = [data[f"f{fields.index(c)}"] for c in "xyz"]
        return np.stack([(c[:, 0] if c.ndim > 1 else c).astype(np.float64) for c in cols], axis=1)
    # binary_compressed: two uint32 (compressed, uncompressed size), then LZF data laid out field by field
    if len(body) < 8:
        raise ObservationError(f"{path}: truncated: binary_compressed data lacks its 8-byte size header")
    size_in, size_out = struct.unpack("<II", body[:8])
    expected = n * sum(dt.itemsize * c for dt, c in zip(field_dtypes, counts, strict=True))
    if size_out != expected:
        raise ObservationError(
            f"{path}: binary_compressed data decompresses to {size_out} bytes but {n} points of the declared "
            f"fields need {expected}"
        )
    if len(body) - 8 < size_in:
        raise ObservationError(
            f"{path}: truncated: {size_in} bytes of compressed data declared, {len(body) - 8} present"
        )
    try:
        raw = lzf_decompress(body[8 : 8 + size_in], size_out)
    except ValueError as exc:
        raise ObservationError(f"{path}: corrupt binary_compressed (LZF) data: {exc}") from exc
    columns, pos = {}, 0
    for name, dt, c in zip(fields, field_dtypes, counts, strict=True):
        nbytes = n * dt.itemsize * c
        if name in "xyz" and len(name) == 1:
            columns[name] = np.frombuffer(raw[pos : pos + nbytes], dtype=dt).reshape(n, c)[:, 0]
        pos += nbytes
    return np.stack([columns[c].astype(np.float64) for c in "xyz"], axis=1)


def write_pcd(points: np.ndarray, path, data: str = "binary") -> Path:
    """Write ``(N, 3)`` points (x y z float32) to a PCD v0.7 file; ``data`` is ``ascii``, ``binary`` or
    ``binary_compressed`` (LZF, field by field, as PCL writes it)."""
    pts = np.ascontiguousarray(points, dtype="<f4")
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ObservationError(f"points must be an (N, 3) array; got shape {pts.shape}")
    if data not in ("ascii", "binary", "binary_compressed"):
        raise ObservationError(f"data must be 'ascii', 'binary' or 'binary_compressed'; got {data!r}")
    header = (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
        f"COUNT 1 1 1\nWIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA {data}\n"
    )
    with open(path, "wb") as fh:
        fh.write(header.encode())
        if data == "ascii":
            np.savetxt(fh, pts, fmt="%.7g")
        elif data == "binary":
            fh.write(pts.tobytes())
        else:
            raw = pts.T.copy().tobytes()  # x of every point, then y, then z
            comp = lzf_compress(raw)
            fh.write(struct.pack("<II", len(comp), len(raw)) + comp)
    return Path(path)


# ---------------------------------------------------------------------------------------------- depth
def load_depth(path, depth_unit: str | None = None) -> np.ndarray:
    """A depth image in **metres** ``(H, W)`` float64 from ``.npy`` or 16-bit ``.png``.

    ``depth_unit`` is ``"m"`` or ``"mm"``, the unit of the numbers in the file. Left out, it follows the
    array's type: integer arrays (``uint16`` as most sensors write) are millimetres, float arrays are
    metres (a float array whose values look like millimetres or centimetres is refused by
    :meth:`Observation.from_depth` with the factor to apply). An ``(H, W, 1)`` array is taken as ``(H, W)``.
    """
    path = Path(path)
    if depth_unit not in (None, "m", "mm"):
        raise ObservationError(f"depth_unit must be 'm', 'mm' or None (from the array type); got {depth_unit!r}")
    if not path.is_file():
        raise ObservationError(f"{path}: no such depth file")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            arr = np.load(path, allow_pickle=False)
        elif suffix == ".png":
            arr = np.asarray(Image.open(path))
            if arr.dtype == np.uint8:
                raise ObservationError(
                    f"{path}: a depth PNG must be 16-bit (millimetres); got 8-bit: that is an image, not depth"
                )
        else:
            raise ObservationError(f"{path}: depth files must be .npy or 16-bit .png; got {suffix!r}")
    except ObservationError:
        raise
    except (ValueError, OSError, EOFError) as exc:
        raise ObservationError(f"{path}: could not read the depth image ({type(exc).__name__}: {exc})") from exc
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    if arr.ndim != 2 or arr.size == 0:
        raise ObservationError(f"{path}: depth must be an (H, W) or (H, W, 1) array; got shape {arr.shape}")
    if arr.dtype.kind not in "fiu":
        raise ObservationError(f"{path}: depth must be numeric (float metres or integer millimetres); got {arr.dtype}")
    integer = arr.dtype.kind in "iu"
    if integer and depth_unit == "m":
        raise ObservationError(
            f"{path}: an integer ({arr.dtype}) depth image in metres has 1 m resolution; integer depth is "
            "normally millimetres: pass depth_unit='mm' (or store float metres)"
        )
    unit = depth_unit or ("mm" if integer else "m")
    depth = arr.astype(np.float64)
    return depth / 1000.0 if unit == "mm" else depth


# ---------------------------------------------------------------------------------------------- calibration
_K_KEYS = ("K", "intrinsics", "intrinsic", "camera_matrix", "cameraMatrix", "intrinsic_matrix", "k")
_POSE_KEYS = (
    "transform_camera_to_world", "T_camera_to_world", "camera_to_world", "cam2world", "T_cam2world", "pose",
    "camera_pose",
)  # fmt: skip
_INVERSE_POSE_KEYS = ("transform_world_to_camera", "T_world_to_camera", "world_to_camera", "world2cam")
_AMBIGUOUS_POSE_KEYS = ("extrinsic", "extrinsics", "T", "RT")
# two frames without a direction: autolab_core's T_camera_world maps camera to world, Drake's X_WC (T_world_camera)
# does too, and other code reads T_a_b as b to a
_SUBSCRIPT_POSE_KEYS = ("T_camera_world", "T_world_camera", "T_cam_world", "T_world_cam")
#: Frame names that a rigid-transform file's ``from_frame`` may not hold: a transform *from* the world is the
#: inverse of a camera pose.
WORLD_FRAME_NAMES = ("world",)
_UNNAMED_FRAMES = ("", "unassigned")  # autolab_core's RigidTransform default from_frame


@dataclass(frozen=True, eq=False)
class IntrinsicsFile:
    """What :func:`read_intrinsics` found in a file.

    - ``K``: the 3x3 pinhole matrix (pixels), rows ``[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]``;
    - ``width_px``, ``height_px``: the image size the intrinsics were calibrated for, None where the file does
      not say; ``size_fields``: the file's names of these two fields (for error messages);
    - ``frame``: the camera frame's name in the file (autolab_core ``_frame``, ROS ``header.frame_id``), None
      where the file names none;
    - ``format``: which form was read (e.g. ``"autolab_core .intr"``); ``path``: the file.
    """

    K: np.ndarray
    width_px: int | None
    height_px: int | None
    frame: str | None
    format: str
    path: Path
    size_fields: tuple[str, str] | None = None


@dataclass(frozen=True, eq=False)
class CameraPoseFile:
    """What :func:`read_camera_pose` found in a file.

    - ``transform_camera_to_world``: the camera's pose, 4x4, metres (it maps camera-frame points to world);
    - ``from_frame``, ``to_frame``: the camera and world frames' names where the file names them (an
      autolab_core ``.tf``), else None;
    - ``format``: which form was read; ``path``: the file.
    """

    transform_camera_to_world: np.ndarray
    from_frame: str | None
    to_frame: str | None
    format: str
    path: Path


def _read_calibration(path: Path, what: str) -> tuple[str, object]:
    """The content of a calibration file, recognised by its content: ``(kind, content)`` with kind
    ``"array"`` (a .npy array or numbers in text), ``"json"`` or ``"yaml"`` (a parsed mapping or list) or
    ``"autolab_tf"`` (``(from_frame, to_frame, numbers)``)."""
    if not path.is_file():
        raise ObservationError(f"{path}: no such {what} file")
    try:
        raw = path.read_bytes()
        if raw.startswith(b"\x93NUMPY"):
            return "array", np.load(path, allow_pickle=False)
        if path.suffix.lower() == ".npy":
            raise ObservationError(f"{path}: not a NumPy .npy file (no \\x93NUMPY header)")
        text = raw.decode("utf-8-sig")  # a byte-order mark, as some Windows editors write, is no content
        if text.lstrip().startswith("{"):
            return "json", json.loads(text)
        lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
        tf = _autolab_tf(lines)
        if tf is not None:
            return "autolab_tf", tf
        if any(_YAML_KEY.match(ln) for ln in lines) or (lines and lines[0].startswith("%YAML")):
            return "yaml", _parse_yaml(text)
        if path.suffix.lower() == ".json":
            return "json", json.loads(text)
        numbers = text.replace(",", " ").replace("[", " ").replace("]", " ")
        rows = [ln.split() for ln in numbers.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
        return "array", np.array([float(v) for row in rows for v in row], dtype=np.float64)
    except ObservationError:
        raise
    except (ValueError, OSError, UnicodeDecodeError) as exc:
        raise ObservationError(f"{path}: could not parse the {what} file ({type(exc).__name__}: {exc})") from exc


def _autolab_tf(lines: list[str]) -> tuple[str, str, list[float]] | None:
    """``(from_frame, to_frame, numbers)`` of an autolab_core ``RigidTransform.save`` file (two frame names,
    then 12 numbers: translation, rotation rows; 13 with a SimilarityTransform's scale), or None."""
    if len(lines) not in (6, 7) or _is_number_line(lines[0]) or _is_number_line(lines[1]):
        return None
    if not all(_is_number_line(ln) for ln in lines[2:]):
        return None
    numbers = [float(v) for ln in lines[2:] for v in ln.split()]
    return (lines[0], lines[1], numbers) if len(numbers) in (12, 13) else None


def _is_number_line(line: str) -> bool:
    try:
        [float(v) for v in line.replace(",", " ").split()]
    except ValueError:
        return False
    return True


def _find_key(d: dict, keys) -> tuple[str, object] | None:
    lower = {str(k).lower(): k for k in d}
    for k in keys:
        if k.lower() in lower:
            return lower[k.lower()], d[lower[k.lower()]]
    return None


def read_intrinsics(path) -> IntrinsicsFile:
    """The intrinsics of a calibration file, with the image size and camera frame where the file gives them.

    The form is recognised by the file's content (the extension is not needed):

    * numbers: ``.npy`` holding a 3x3 (or 9-element) array; text with 9 numbers (3 rows of 3, row-major);
    * JSON with ``fx``, ``fy``, ``cx``, ``cy`` (optional ``skew``, ``width``, ``height``), or a ``K`` /
      ``intrinsics`` / ``camera_matrix`` key holding a 3x3 list, 9 numbers row-major, or such an object;
    * autolab_core ``.intr`` (``CameraIntrinsics.save``, used by GQ-CNN and Dex-Net): JSON with ``_fx``,
      ``_fy``, ``_cx``, ``_cy``, ``_skew``, ``_height``, ``_width``, ``_frame``;
    * ROS ``sensor_msgs/CameraInfo`` as YAML or JSON: ``K`` (ROS 1) or ``k`` (ROS 2), 9 numbers row-major,
      with ``width``, ``height`` and ``header.frame_id`` (a ``binning`` above 1 or a partial ``roi`` is
      refused: K is the full-resolution camera's);
    * ROS ``camera_calibration`` / ``camera_info_manager`` YAML, and OpenCV's ``FileStorage`` YAML:
      ``camera_matrix: {rows: 3, cols: 3, data: [...]}`` with ``image_width``, ``image_height``;
    * Open3D ``PinholeCameraIntrinsic`` JSON (``intrinsic_matrix``: 9 numbers column-major, ``width``,
      ``height``), also nested as the ``intrinsic`` of a ``PinholeCameraParameters`` file.

    YAML is read by a small parser of the subset these tools write (mappings, block and flow sequences,
    scalars, comments, ``%YAML`` and ``---`` lines, ``!!`` tags ignored; only the first document). Distortion
    coefficients are not applied: the planner back-projects with the pinhole model, so pass rectified images.
    Raises :class:`ObservationError` naming the file, the field and the fix.
    """
    path = Path(path)
    kind, content = _read_calibration(path, "intrinsics")
    if kind == "autolab_tf":
        raise ObservationError(
            f"{path}: this is an autolab_core rigid transform ({content[0]!r} -> {content[1]!r}), not intrinsics: "
            "pass it as transform_camera_to_world"
        )
    if kind == "yaml":
        if not isinstance(content, dict) or _find_key(content, ("camera_matrix", "K")) is None:
            keys = sorted(content) if isinstance(content, dict) else type(content).__name__
            raise ObservationError(
                f"{path}: intrinsics files must be .npy, .txt or .json (see load_intrinsics), an autolab_core .intr, "
                "or a ROS / OpenCV calibration YAML with a 'camera_matrix' (rows, cols, data) or 'K' / 'k' field; "
                f"this YAML has neither (keys {keys})"
            )
    if isinstance(content, dict):
        return _intrinsics_from_mapping(content, path, "YAML" if kind == "yaml" else "JSON")
    return IntrinsicsFile(_K_from_numbers(content, path), None, None, None, "numbers", path)


def _intrinsics_from_mapping(d: dict, path: Path, language: str) -> IntrinsicsFile:
    if "_fx" in d or "_frame" in d:
        return _autolab_intrinsics(d, path)
    if str(d.get("class_name", "")) == "PinholeCameraParameters" or isinstance(d.get("intrinsic"), dict):
        inner = d.get("intrinsic")
        if not isinstance(inner, dict):
            raise ObservationError(f"{path}: an Open3D PinholeCameraParameters file needs an 'intrinsic' object")
        return _intrinsics_from_mapping(inner, path, language)
    if _find_key(d, ("fx",)) is not None:
        return _fx_intrinsics(d, path, "JSON (fx, fy, cx, cy)")
    hit = _find_key(d, _K_KEYS)
    if hit is None:
        raise ObservationError(
            f"{path}: no intrinsics found: the {language} needs fx, fy, cx, cy keys or a 'K' / 'intrinsics' key "
            f"(has {sorted(map(str, d))})"
        )
    key, value = hit
    low = key.lower()
    if low == "intrinsic_matrix":  # Open3D writes Eigen's storage order: column-major
        K = _K_from_numbers(value, path, column_major=_n_numbers(value) == 9, field="intrinsic_matrix")
        return _sized(K, d, ("width", "height"), None, "Open3D PinholeCameraIntrinsic", path)
    if isinstance(value, dict) and _find_key(value, ("data",)) is not None:  # camera_calibration, OpenCV
        K = _matrix_field(value, key, path)
        fmt = "OpenCV FileStorage YAML" if "dt" in value else f"ROS camera_calibration {language}"
        return _sized(K, d, ("image_width", "image_height"), None, fmt, path)
    if isinstance(value, dict):
        return _fx_intrinsics(value, path, f"{language} ({key}: fx, fy, cx, cy)")
    K = _K_from_numbers(value, path, field=key)
    if low == "k" and any(k in d for k in ("height", "width", "header", "distortion_model", "D", "d")):
        _check_camera_info_binning(d, path)
        header = d.get("header")
        frame = header.get("frame_id") if isinstance(header, dict) else None
        fmt = f"ROS {'1' if key == 'K' else '2'} CameraInfo {language}"
        return _sized(K, d, ("width", "height"), str(frame) if frame else None, fmt, path)
    return _sized(K, d, ("width", "height"), None, language, path)


def _autolab_intrinsics(d: dict, path: Path) -> IntrinsicsFile:
    """autolab_core ``CameraIntrinsics`` JSON (``.intr``): ``_fx _fy _cx _cy _skew _height _width _frame``."""
    missing = [k for k in ("_fx", "_fy", "_cx", "_cy") if k not in d]
    if missing:
        raise ObservationError(
            f"{path}: an autolab_core .intr file needs _fx, _fy, _cx, _cy; missing {missing} (write it with "
            "CameraIntrinsics.save)"
        )
    values = {}
    for k in ("_fx", "_fy", "_cx", "_cy", "_skew"):
        try:
            values[k] = float(d.get(k) or 0.0) if k == "_skew" else float(d[k])
        except (TypeError, ValueError) as exc:
            raise ObservationError(f"{path}: field {k} must be a number (pixels); got {d.get(k)!r}") from exc
    K = np.array([[values["_fx"], values["_skew"], values["_cx"]], [0.0, values["_fy"], values["_cy"]], [0, 0, 1.0]])
    frame = d.get("_frame")
    return _sized(_as_K(K, path), d, ("_width", "_height"), str(frame) if frame else None, "autolab_core .intr", path)


def _fx_intrinsics(d: dict, path: Path, fmt: str) -> IntrinsicsFile:
    g = {str(k).lower(): v for k, v in d.items()}
    missing = [k for k in ("fx", "fy", "cx", "cy") if k not in g]
    if missing:
        raise ObservationError(f"{path}: intrinsics need all of fx, fy, cx, cy; missing {missing}")
    try:
        fx, fy, cx, cy = (float(g[k]) for k in ("fx", "fy", "cx", "cy"))
        skew = float(g.get("skew", 0.0))
    except (TypeError, ValueError) as exc:
        raise ObservationError(f"{path}: fx, fy, cx, cy must be numbers ({exc})") from exc
    K = _as_K(np.array([[fx, skew, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]]), path)
    return _sized(K, d, ("width", "height"), None, fmt, path)


def _sized(K, d: dict, fields: tuple[str, str], frame, fmt: str, path: Path) -> IntrinsicsFile:
    """An :class:`IntrinsicsFile` with the image size from ``d``'s ``fields`` (width, height), where given."""
    size = []
    for name in fields:
        hit = _find_key(d, (name,))
        value = None if hit is None else hit[1]
        if value is None or value == 0:  # ROS CameraInfo leaves 0 for "unknown"; autolab_core None
            size.append(None)
            continue
        bad = isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value)
        if bad or value != int(value) or value < 0:
            raise ObservationError(f"{path}: field {name} must be the image size in whole pixels; got {value!r}")
        size.append(int(value))
    if (size[0] is None) != (size[1] is None):
        size = [None, None]  # half a size checks nothing
    return IntrinsicsFile(K, size[0], size[1], frame, fmt, path, fields if size[0] is not None else None)


def _check_camera_info_binning(d: dict, path: Path) -> None:
    for name in ("binning_x", "binning_y"):
        value = d.get(name, 0)
        if isinstance(value, int | float) and value > 1:
            raise ObservationError(
                f"{path}: {name} is {value:g}: the image is binned, and CameraInfo's K is the full-resolution "
                "camera's. Divide fx, fy, cx, cy by the binning (or publish unbinned images)"
            )
    roi = d.get("roi")
    if isinstance(roi, dict) and (roi.get("width") or 0) not in (0, d.get("width")):
        raise ObservationError(
            f"{path}: roi is a {roi.get('width')} x {roi.get('height')} crop of the image; CameraInfo's K is the "
            "full image's: subtract roi.x_offset, roi.y_offset from cx, cy (or publish the full image)"
        )


def _n_numbers(value) -> int:
    try:
        return int(np.asarray(value, dtype=np.float64).size)
    except (TypeError, ValueError):
        return -1


def _matrix_field(value: dict, key: str, path: Path) -> np.ndarray:
    """A ``{rows, cols, data}`` matrix (camera_calibration, OpenCV FileStorage) as K."""
    rows, cols = value.get("rows"), value.get("cols")
    if (rows, cols) != (3, 3):
        raise ObservationError(f"{path}: field {key} must be a 3x3 matrix (rows: 3, cols: 3); got {rows} x {cols}")
    return _K_from_numbers(_find_key(value, ("data",))[1], path, field=f"{key}.data")


def _K_from_numbers(content, path: Path, column_major: bool = False, field: str | None = None) -> np.ndarray:
    where = f" (field {field})" if field else ""
    try:
        arr = np.asarray(content, dtype=np.float64)
    except (ValueError, TypeError) as exc:
        raise ObservationError(f"{path}: the intrinsics{where} are not numeric ({exc})") from exc
    if arr.size != 9:
        raise ObservationError(
            f"{path}: intrinsics{where} must be 9 numbers (a 3x3 matrix); got {arr.size} ({arr.shape})"
        )
    K = arr.reshape(3, 3)
    return _as_K(K.T if column_major else K, path)


def load_intrinsics(path) -> np.ndarray:
    """The 3x3 pinhole matrix ``K`` (pixels) of a calibration file; :func:`read_intrinsics` lists the forms
    (numbers, JSON, autolab_core ``.intr``, ROS CameraInfo / camera_calibration YAML, OpenCV YAML, Open3D)."""
    return read_intrinsics(path).K


def _as_K(K: np.ndarray, path: Path) -> np.ndarray:
    if not np.all(np.isfinite(K)):
        raise ObservationError(f"{path}: the intrinsics hold NaN or inf")
    if not np.allclose(K[2], [0, 0, 1]):
        hint = ""
        if np.allclose(K[:, 2], [0, 0, 1]) and K[2, 0] > 0 and K[2, 1] > 0:
            hint = " It looks transposed (column-major): store K as rows [[fx,0,cx],[0,fy,cy],[0,0,1]]."
        raise ObservationError(f"{path}: K's last row must be [0, 0, 1]; got {K[2].tolist()}.{hint}")
    if K[0, 0] <= 0 or K[1, 1] <= 0:
        raise ObservationError(f"{path}: K's focal lengths fx, fy must be positive; got {K[0, 0]}, {K[1, 1]}")
    return K


def read_camera_pose(path) -> CameraPoseFile:
    """The camera pose ``transform_camera_to_world`` of a file, with its frame names where the file has them.

    The form is recognised by the file's content:

    * numbers: ``.npy`` holding a 4x4 (or 3x4) array; text with 16 (or 12) numbers, row-major;
    * JSON with one of the keys ``transform_camera_to_world``, ``camera_to_world``, ``cam2world``, ``pose``,
      ``camera_pose`` (a 4x4 list or 16 numbers, row-major); a ``world_to_camera`` key is inverted. An
      ``extrinsic(s)`` or ``T`` key is refused: tools disagree on its direction (OpenCV and Open3D extrinsics
      map world to camera), so rename it to say which it is; so is ``T_camera_world`` / ``T_world_camera``
      (autolab_core's ``T_camera_world`` maps camera to world, other code reads ``T_a_b`` as b to a);
    * Open3D ``PinholeCameraParameters`` JSON (``class_name`` says so): its ``extrinsic`` (16 numbers,
      column-major) maps world to camera and is inverted;
    * autolab_core ``.tf`` (``RigidTransform.save``): a line ``from_frame``, a line ``to_frame``, the
      translation (3 numbers, m) and the rotation's 3 rows. It maps ``from_frame`` coordinates to ``to_frame``
      (``p_to = R p_from + t``), so a camera pose is the file whose ``from_frame`` is the camera and whose
      ``to_frame`` is the world (GQ-CNN's ``primesense_overhead`` -> ``world``). A file *from* ``world`` is
      the inverse of a camera pose and is refused with the fix.

    Raises :class:`ObservationError` naming the file, the field and the fix.
    """
    path = Path(path)
    kind, content = _read_calibration(path, "camera pose")
    if kind == "autolab_tf":
        return _autolab_pose(*content, path)
    invert, from_frame, to_frame, fmt = False, None, None, "numbers"
    if isinstance(content, dict):
        intrinsics = "_fx" in content or _find_key(content, ("camera_matrix", "intrinsic_matrix", "K"))
        if intrinsics and _find_key(content, _POSE_KEYS + _INVERSE_POSE_KEYS) is None:
            raise ObservationError(
                f"{path}: this is an intrinsics file (keys {sorted(map(str, content))[:8]}), not a camera pose: "
                "pass it as K"
            )
        if kind == "yaml":
            raise ObservationError(
                f"{path}: camera pose files must be numbers (.npy, .txt), JSON or an autolab_core .tf; YAML is read "
                f"for intrinsics only (keys {sorted(map(str, content))[:8]})"
            )
        fmt = "JSON"
        if str(content.get("class_name", "")) == "PinholeCameraParameters":
            if "extrinsic" not in content:
                raise ObservationError(f"{path}: an Open3D PinholeCameraParameters file needs an 'extrinsic' field")
            content = np.asarray(content["extrinsic"], dtype=np.float64).reshape(-1, 4).T  # column-major
            invert, fmt = True, "Open3D PinholeCameraParameters"
        else:
            hit = _find_key(content, _POSE_KEYS)
            if hit is None:
                hit = _find_key(content, _INVERSE_POSE_KEYS)
                invert = hit is not None
            if hit is None:
                sub = _find_key(content, _SUBSCRIPT_POSE_KEYS)
                if sub is not None:
                    raise ObservationError(
                        f"{path}: the key {sub[0]!r} names two frames but not which way it maps (autolab_core's "
                        "T_camera_world maps camera to world, and so does Drake's X_WC, T_world_camera; other code "
                        "reads T_a_b as from b to a). Rename it to 'transform_camera_to_world' or "
                        "'transform_world_to_camera'"
                    )
                amb = _find_key(content, _AMBIGUOUS_POSE_KEYS)
                if amb is not None:
                    raise ObservationError(
                        f"{path}: the key {amb[0]!r} does not say which way the transform maps (OpenCV and Open3D "
                        "extrinsics map world to camera; many datasets store camera to world). Rename it to "
                        "'transform_camera_to_world' or 'transform_world_to_camera'"
                    )
                raise ObservationError(
                    f"{path}: no camera pose found: the JSON needs a 'transform_camera_to_world' (or "
                    f"'camera_to_world', 'pose') key, or 'transform_world_to_camera' (has {sorted(content)})"
                )
            content = hit[1]
    T = _pose_from_numbers(content, path)
    if invert:
        T = _inverse(T)
    return CameraPoseFile(T, from_frame, to_frame, fmt, path)


def _pose_from_numbers(content, path: Path) -> np.ndarray:
    try:
        arr = np.asarray(content, dtype=np.float64)
    except (ValueError, TypeError) as exc:
        raise ObservationError(f"{path}: the camera pose is not numeric ({exc})") from exc
    if arr.size == 12:
        arr = np.vstack([arr.reshape(3, 4), [0.0, 0.0, 0.0, 1.0]])
    if arr.size != 16:
        raise ObservationError(f"{path}: a camera pose must be 16 numbers (4x4) or 12 (3x4); got {arr.size}")
    T = arr.reshape(4, 4)
    if not np.all(np.isfinite(T)):
        raise ObservationError(f"{path}: the camera pose holds NaN or inf")
    if not np.allclose(T[3], [0, 0, 0, 1]):
        hint = " It looks transposed: store it row-major." if np.allclose(T[:, 3], [0, 0, 0, 1]) else ""
        raise ObservationError(f"{path}: a 4x4 pose's last row must be [0, 0, 0, 1]; got {T[3].tolist()}.{hint}")
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0:
        scales = np.linalg.norm(R, axis=0)
        raise ObservationError(
            f"{path}: the pose's 3x3 block is not a rotation (R R^T differs from I by "
            f"{np.abs(R @ R.T - np.eye(3)).max():.1e}, det {np.linalg.det(R):.3f}, column lengths "
            f"{np.array2string(scales, precision=3)}): a camera pose is rigid. A scaled block is a similarity "
            "transform (take the scale out and apply it to the points); a det of -1 is a mirrored frame"
        )
    U, _, Vt = np.linalg.svd(R)  # a file's rounded decimals leave R slightly off orthonormal
    T[:3, :3] = U @ Vt
    return T


def _inverse(T: np.ndarray) -> np.ndarray:
    R, t = T[:3, :3], T[:3, 3]
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = R.T, -R.T @ t
    return out


def _autolab_pose(from_frame: str, to_frame: str, numbers: list[float], path: Path) -> CameraPoseFile:
    """An autolab_core ``.tf`` as a camera pose; see :func:`read_camera_pose` for the direction rule."""
    if len(numbers) == 13:
        raise ObservationError(
            f"{path}: this is an autolab_core SimilarityTransform (a scale line after the frames), not a rigid "
            "camera pose: save a RigidTransform"
        )
    if from_frame.lower() in WORLD_FRAME_NAMES and to_frame.lower() not in WORLD_FRAME_NAMES:
        raise ObservationError(
            f"{path}: this transform maps {from_frame!r} (from_frame, line 1) to {to_frame!r} (to_frame, line 2): "
            "it is the world-to-camera transform, the inverse of the camera pose. Save its inverse "
            "(autolab_core: RigidTransform.load(path).inverse().save(new_path), which swaps the frames) or pass "
            "np.linalg.inv of the 4x4 as transform_camera_to_world"
        )
    T = np.eye(4)
    T[:3, 3] = numbers[:3]
    T[:3, :3] = np.reshape(numbers[3:], (3, 3))  # rows, as RigidTransform.save writes them
    R = T[:3, :3]
    if not np.all(np.isfinite(T)):
        raise ObservationError(f"{path}: the transform holds NaN or inf")
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0:
        raise ObservationError(
            f"{path}: the rotation (lines 4-6) is not a rotation matrix (R R^T differs from I by "
            f"{np.abs(R @ R.T - np.eye(3)).max():.1e}, det {np.linalg.det(R):.3f}): the rows must be orthonormal"
        )
    U, _, Vt = np.linalg.svd(R)  # the file's 6 decimals leave R about 1e-6 off orthonormal
    T[:3, :3] = U @ Vt
    named = [None if f.lower() in _UNNAMED_FRAMES else f for f in (from_frame, to_frame)]
    return CameraPoseFile(T, named[0], named[1], "autolab_core .tf", path)


def load_transform_camera_to_world(path) -> np.ndarray:
    """The camera pose ``transform_camera_to_world`` (4x4, metres; OpenCV camera axes) of a file;
    :func:`read_camera_pose` lists the forms (numbers, JSON, Open3D, autolab_core ``.tf``)."""
    return read_camera_pose(path).transform_camera_to_world


# ---------------------------------------------------------------------------------------------- YAML subset
_YAML_KEY = re.compile(r"""^(?:[A-Za-z_][\w.\-/]*|"[^"]*"|'[^']*')\s*:(?:\s|$)""")


def _parse_yaml(text: str):
    """The first document of a YAML file in the subset calibration tools write: block mappings and
    sequences by indentation (spaces), flow sequences and mappings (which may span lines), plain and quoted
    scalars, comments; ``%`` directives, ``---`` / ``...`` markers and ``!!`` tags are skipped. Anchors,
    multi-line strings and sequences of mappings are not read (``ValueError`` naming the line)."""
    lines: list[tuple[int, int, str]] = []  # (line number, indentation, content)
    pending: tuple[int, int, str] | None = None  # a flow collection still open
    for no, raw in enumerate(text.splitlines(), 1):
        line = _strip_yaml_comment(raw).rstrip()
        content = line.strip()
        if pending is not None:
            if content:
                pending = (pending[0], pending[1], f"{pending[2]} {content}")
            if _flow_depth(pending[2]) == 0:
                lines.append(pending)
                pending = None
            continue
        if not content or content.startswith("%"):
            continue
        if content in ("---", "...") or content.startswith("--- "):
            if lines:
                break  # the first document only (`rostopic echo` separates messages with ---)
            continue
        indent = len(line) - len(line.lstrip(" "))
        if line[: indent + 1].lstrip(" ").startswith("\t"):
            raise ValueError(f"YAML line {no}: tab indentation")
        if _flow_depth(content) > 0:
            pending = (no, indent, content)
        else:
            lines.append((no, indent, content))
    if pending is not None:
        raise ValueError(f"YAML line {pending[0]}: a '[' or '{{' is never closed")
    if not lines:
        return {}
    value, i = _yaml_block(lines, 0, lines[0][1])
    if i < len(lines):
        raise ValueError(f"YAML line {lines[i][0]}: unexpected indentation")
    return value


def _strip_yaml_comment(line: str) -> str:
    quote = None
    for i, ch in enumerate(line):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'" and (i == 0 or line[i - 1] in " [{,:"):
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _flow_depth(text: str) -> int:
    depth, quote = 0, None
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
    return depth


def _yaml_block(lines, i: int, indent: int):
    content = lines[i][2]
    if content == "-" or content.startswith("- "):
        out = []
        while i < len(lines) and lines[i][1] == indent and (lines[i][2] == "-" or lines[i][2].startswith("- ")):
            no, _, item = lines[i]
            item = item[1:].strip()
            if not item or _YAML_KEY.match(item):
                raise ValueError(f"YAML line {no}: sequences of mappings or nested blocks are not read")
            out.append(_yaml_flow(item, no))
            i += 1
        return out, i
    out = {}
    while i < len(lines) and lines[i][1] == indent:
        no, _, content = lines[i]
        match = _YAML_KEY.match(content)
        if match is None:
            raise ValueError(f"YAML line {no}: expected 'key: value', got {content[:60]!r}")
        key = match.group(0).rstrip().rstrip(":").rstrip().strip("\"'")
        rest = _strip_tag(content[match.end() :].strip())
        i += 1
        if rest:
            value = _yaml_flow(rest, no)
        elif i < len(lines) and (
            lines[i][1] > indent or (lines[i][1] == indent and (lines[i][2] == "-" or lines[i][2].startswith("- ")))
        ):
            value, i = _yaml_block(lines, i, lines[i][1])
        else:
            value = None
        if key in out:
            raise ValueError(f"YAML line {no}: the key {key!r} appears twice")
        out[key] = value
    if i < len(lines) and lines[i][1] > indent:
        raise ValueError(f"YAML line {lines[i][0]}: unexpected indentation")
    return out, i


def _strip_tag(text: str) -> str:
    """``text`` without a leading ``!!tag`` (OpenCV's ``!!opencv-matrix``)."""
    if text.startswith("!"):
        return text.split(None, 1)[1] if " " in text else ""
    return text


def _yaml_flow(text: str, no: int):
    text = _strip_tag(text.strip())
    if not text.startswith(("[", "{")):
        return _yaml_scalar(text)
    value, pos = _flow_value(text, 0, no)
    if text[pos:].strip():
        raise ValueError(f"YAML line {no}: text after a closed collection: {text[pos:][:40]!r}")
    return value


def _flow_value(text: str, pos: int, no: int):
    """The flow value starting at ``text[pos]`` and the position after it."""
    while pos < len(text) and text[pos] == " ":
        pos += 1
    if pos < len(text) and text[pos] in "[{":
        closing = "]" if text[pos] == "[" else "}"
        items: list = []
        mapping: dict = {}
        pos += 1
        while True:
            while pos < len(text) and text[pos] in " ,":
                pos += 1
            if pos >= len(text):
                raise ValueError(f"YAML line {no}: {closing!r} missing")
            if text[pos] == closing:
                return (items if closing == "]" else mapping), pos + 1
            if closing == "}":
                colon = text.find(":", pos)
                if colon < 0:
                    raise ValueError(f"YAML line {no}: expected 'key: value' in a flow mapping")
                key = text[pos:colon].strip().strip("\"'")
                mapping[key], pos = _flow_value(text, colon + 1, no)
            else:
                value, pos = _flow_value(text, pos, no)
                items.append(value)
            while pos < len(text) and text[pos] == " ":
                pos += 1
            if pos < len(text) and text[pos] not in ",]}":
                raise ValueError(f"YAML line {no}: expected ',' or {closing!r} at {text[pos:][:20]!r}")
    end = pos
    if end < len(text) and text[end] in "\"'":
        end = text.find(text[pos], pos + 1)
        if end < 0:
            raise ValueError(f"YAML line {no}: an unclosed quote")
        return text[pos + 1 : end], end + 1
    while end < len(text) and text[end] not in ",]}":
        end += 1
    return _yaml_scalar(text[pos:end].strip()), end


_YAML_CONSTANTS = {
    "true": True, "false": False, "yes": True, "no": False, "null": None, "~": None, "": None,
    ".inf": float("inf"), "+.inf": float("inf"), "-.inf": float("-inf"), ".nan": float("nan"),
}  # fmt: skip


def _yaml_scalar(text: str):
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    if text.lower() in _YAML_CONSTANTS:
        return _YAML_CONSTANTS[text.lower()]
    if re.fullmatch(r"[-+]?\d+", text):
        return int(text)
    if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", text):
        return float(text)
    return text


def calibration_inputs(K, transform_camera_to_world):
    """``(K, IntrinsicsFile | None, T, CameraPoseFile | None)``: arrays as given, files read; a pose file whose
    frames contradict the intrinsics file's camera frame is refused."""
    k_file = read_intrinsics(K) if isinstance(K, str | Path) else None
    t_file = read_camera_pose(transform_camera_to_world) if isinstance(transform_camera_to_world, str | Path) else None
    if k_file is not None and t_file is not None and k_file.frame and t_file.from_frame:
        if t_file.from_frame != k_file.frame:
            turned = t_file.to_frame == k_file.frame
            raise ObservationError(
                f"{t_file.path}: this transform maps {t_file.from_frame!r} to {t_file.to_frame!r}, but the "
                f"intrinsics {k_file.path.name} are of the camera frame {k_file.frame!r}: "
                + (
                    "it maps the world into the camera, the inverse of the camera pose. Save its inverse "
                    "(from_frame the camera, to_frame the world)"
                    if turned
                    else "the pose is of another camera. Pass the pose of the camera these intrinsics describe "
                    "(or, if it is the same camera, give both files the same frame name)"
                )
            )
    K = k_file.K if k_file is not None else K
    T = t_file.transform_camera_to_world if t_file is not None else transform_camera_to_world
    return K, k_file, T, t_file


def check_calibrated_size(shape: tuple[int, int], k_file: IntrinsicsFile | None, path: Path) -> None:
    """A depth image ``(H, W)`` must be the size its intrinsics file says it was calibrated for."""
    if k_file is None or k_file.width_px is None:
        return
    h, w = shape
    if (h, w) == (k_file.height_px, k_file.width_px):
        return
    fw, fh = k_file.size_fields
    hint = (
        "it is transposed: pass depth.T (an image is H rows by W columns)"
        if (h, w) == (k_file.width_px, k_file.height_px)
        else "a resized or cropped image needs intrinsics scaled or shifted with it (fx, fy, cx, cy), or pass "
        "the image the intrinsics were calibrated for"
    )
    raise ObservationError(
        f"{path}: the depth image is {w} x {h} pixels (W x H) but {k_file.path.name} was calibrated for "
        f"{k_file.width_px} x {k_file.height_px} (fields {fw}, {fh}): {hint}"
    )


def note_calibration(obs, k_file: IntrinsicsFile | None, t_file: CameraPoseFile | None) -> None:
    """Record in ``obs.metadata`` which calibration files were read, their forms and frame names."""
    if k_file is not None:
        obs.metadata["intrinsics_file"] = str(k_file.path)
        obs.metadata["intrinsics_format"] = k_file.format
        if k_file.frame:
            obs.metadata["camera_frame"] = k_file.frame
    if t_file is not None:
        obs.metadata["camera_pose_file"] = str(t_file.path)
        obs.metadata["camera_pose_format"] = t_file.format
        if t_file.from_frame:
            obs.metadata["camera_frame"] = t_file.from_frame
        if t_file.to_frame:
            obs.metadata["world_frame"] = t_file.to_frame


# ---------------------------------------------------------------------------------------------- observations
def drop_nan_rows(points: np.ndarray) -> tuple[np.ndarray, int]:
    ok = np.all(np.isfinite(points), axis=1)
    return points[ok], int((~ok).sum())
