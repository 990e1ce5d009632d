"""Observation files: ``.npz``, ``.ply`` (ASCII and binary little-endian), ``.pcd`` (ascii, binary), and
16-bit PNG depth in millimetres. Point files hold x y z in metres in the world frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from grasp_opt.errors import ObservationError

__all__ = ["load_observation", "read_pcd", "read_ply", "save_observation", "write_ply"]

_PLY_TYPES = {
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8", "uchar": "u1", "uint8": "u1",
    "char": "i1", "int8": "i1", "ushort": "u2", "uint16": "u2", "short": "i2", "int16": "i2",
    "uint": "u4", "uint32": "u4", "int": "i4", "int32": "i4",
}  # fmt: skip


def read_ply(path: Path) -> np.ndarray:
    """The vertex x, y, z of a PLY file as ``(N, 3)`` float64."""
    with open(path, "rb") as fh:
        if fh.readline().strip() != b"ply":
            raise ObservationError(f"{path}: not a PLY file (first line is not 'ply')")
        fmt, props, n, in_vertex = None, [], 0, False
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
                in_vertex = tok[1] == "vertex"
                if in_vertex:
                    n = int(tok[2])
            elif tok[0] == "property" and in_vertex:
                if tok[1] == "list":
                    raise ObservationError(f"{path}: list properties on vertices are not supported")
                props.append((tok[2], _PLY_TYPES[tok[1]]))
            elif tok[0] == "end_header":
                break
        names = [p[0] for p in props]
        if not {"x", "y", "z"} <= set(names):
            raise ObservationError(f"{path}: PLY vertices lack x, y, z properties (have {names})")
        if fmt == "ascii":
            data = np.loadtxt(fh, max_rows=n, ndmin=2)
            cols = [names.index(c) for c in "xyz"]
            return data[:, cols].astype(np.float64)
        if fmt not in ("binary_little_endian", "binary_big_endian"):
            raise ObservationError(f"{path}: unknown PLY format {fmt!r}")
        end = "<" if fmt == "binary_little_endian" else ">"
        dtype = np.dtype([(nm, end + t) for nm, t in props])
        data = np.frombuffer(fh.read(dtype.itemsize * n), dtype=dtype, count=n)
        return np.stack([data[c].astype(np.float64) for c in "xyz"], axis=1)


def write_ply(points: np.ndarray, path: Path, binary: bool = True) -> Path:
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


def read_pcd(path: Path) -> np.ndarray:
    """The x, y, z fields of a PCD file (DATA ascii or binary) as ``(N, 3)`` float64."""
    with open(path, "rb") as fh:
        header = {}
        while True:
            line = fh.readline()
            if not line:
                raise ObservationError(f"{path}: PCD header has no DATA line")
            tok = line.decode("ascii", "replace").split()
            if not tok or tok[0].startswith("#"):
                continue
            header[tok[0].upper()] = tok[1:]
            if tok[0].upper() == "DATA":
                break
        fields = header.get("FIELDS", [])
        if not {"x", "y", "z"} <= set(fields):
            raise ObservationError(f"{path}: PCD lacks x, y, z fields (has {fields})")
        n = int(header["POINTS"][0]) if "POINTS" in header else int(header["WIDTH"][0]) * int(header["HEIGHT"][0])
        mode = header["DATA"][0]
        if mode == "ascii":
            data = np.loadtxt(fh, max_rows=n, ndmin=2)
            return data[:, [fields.index(c) for c in "xyz"]].astype(np.float64)
        if mode != "binary":
            raise ObservationError(f"{path}: PCD DATA {mode!r} is not supported (use ascii or binary)")
        sizes, types = header["SIZE"], header["TYPE"]
        counts = header.get("COUNT", ["1"] * len(fields))
        kinds = {"F": "f", "U": "u", "I": "i"}
        dtype = np.dtype(
            [(f, f"<{kinds[t]}{s}", (int(c),)) if int(c) > 1 else (f, f"<{kinds[t]}{s}")
             for f, s, t, c in zip(fields, sizes, types, counts, strict=True)]
        )  # fmt: skip
        data = np.frombuffer(fh.read(dtype.itemsize * n), dtype=dtype, count=n)
        return np.stack([data[c].astype(np.float64) for c in "xyz"], axis=1)


def _drop_nan_rows(points: np.ndarray) -> tuple[np.ndarray, int]:
    ok = np.all(np.isfinite(points), axis=1)
    return points[ok], int((~ok).sum())


def load_observation(path: Path, K=None, transform_camera_to_world=None, **kwargs):
    from grasp_opt.observation import Observation

    if not path.is_file():
        raise ObservationError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".npz":
        with np.load(path, allow_pickle=False) as z:
            d = {k: z[k] for k in z.files}
        if "depth" in d and "K" in d:
            obs = Observation.from_depth(
                d["depth"], d["K"], d["transform_camera_to_world"], rgb=d.get("rgb"), mask=d.get("mask"),
                rgb_K=d.get("rgb_K"), transform_rgb_camera_to_world=d.get("transform_rgb_camera_to_world"),
            )  # fmt: skip
            return obs
        if "points" not in d:
            raise ObservationError(f"{path}: .npz needs a 'points' array (N, 3) or 'depth' + 'K' arrays")
        return Observation.from_points(d["points"], d.get("transform_camera_to_world", transform_camera_to_world))
    if suffix in (".ply", ".pcd"):
        pts = read_ply(path) if suffix == ".ply" else read_pcd(path)
        pts, dropped = _drop_nan_rows(pts)  # PCD/PLY from sensors mark holes as NaN
        obs = Observation.from_points(pts, transform_camera_to_world, **kwargs)
        obs.dropped_invalid = dropped
        return obs
    if suffix == ".png":
        from PIL import Image

        img = np.asarray(Image.open(path))
        if img.dtype != np.uint16 and img.dtype != np.int32:
            raise ObservationError(
                f"{path}: a depth PNG must be 16-bit (millimetres); got {img.dtype}. An 8-bit PNG is an image, "
                "not depth"
            )
        if K is None or transform_camera_to_world is None:
            raise ObservationError(f"{path}: a depth PNG needs K and transform_camera_to_world (pass both to load)")
        return Observation.from_depth(img.astype(np.float64) / 1000.0, K, transform_camera_to_world, **kwargs)
    raise ObservationError(f"{path}: unknown file type {suffix!r}; use .npz, .ply, .pcd or 16-bit .png depth")


def save_observation(obs, path: Path) -> Path:
    arrays = {"points": obs.points, "transform_camera_to_world": obs.transform_camera_to_world}
    for name in ("depth", "K", "rgb", "rgb_K", "transform_rgb_camera_to_world", "mask"):
        v = getattr(obs, name)
        if v is not None:
            arrays[name] = v
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **arrays)
    return path
