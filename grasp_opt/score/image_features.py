"""Per-pixel image features for P(y=1 | theta, I): the filter bank of Saxena et al. (2006).

The RGB image is first reduced to :data:`BASE_WIDTH` pixels wide (area averaging). On the intensity channel
Y: Laws' 3x3 masks (the 9 outer products of L3 = [1 2 1], E3 = [-1 0 1], S3 = [-1 2 -1]) and 6 oriented
edge filters (derivatives of a Gaussian, sigma 1 px, at 0, 30, ..., 150 degrees); and the two colour
channels Cb, Cr. Each response's energy (absolute value; the colour channels as they are) is averaged
over a 3x3 patch, at three scales (the base image, and reduced by 3 and by 9, brought back to the base
grid): 17 filters x 3 scales = 51 features per pixel, named ``{filter}_s{scale}``: version ``filterbank-v1``.

Version ``filterbank-context-v2`` (:data:`IMAGE_FEATURE_VERSION`, what training fits now) adds 15 context maps on
the same base grid, which say where a pixel lies in the object's image rather than what its 3x3 patch holds:
``edge_dist_p{80,90,95}`` (log(1 + the distance in base pixels to the nearest pixel whose gradient magnitude, a
derivative of a Gaussian of sigma 1 px on Y, passes that percentile of the image's)); ``fg_g{1,2,4,8,16}`` (the
colour distance from the median colour of the image's border, the likely background, smoothed by a Gaussian of
that sigma in base pixels) and ``grad_g{1,2,4,8,16}`` (the gradient magnitude, smoothed the same); and two
centre-surround differences, ``fg_cs2_8`` and ``fg_cs4_16``. Its 66 names begin with version 1's 51, in order,
so a classifier of either version reads the first ``len(feature_names)`` columns of the same maps
(:func:`image_feature_maps` computes version 2's).
"""

from __future__ import annotations

import numpy as np
from PIL import Image
from scipy import ndimage

from grasp_opt.jit import compiled

__all__ = [
    "BASE_WIDTH",
    "IMAGE_FEATURE_VERSION",
    "IMAGE_FEATURE_VERSIONS",
    "image_feature_maps",
    "image_feature_names",
    "sample_maps",
]

#: The definitions a classifier may be trained on; each one's names begin with the previous one's.
IMAGE_FEATURE_VERSIONS = ("filterbank-v1", "filterbank-context-v2")
#: The definition training fits now.
IMAGE_FEATURE_VERSION = IMAGE_FEATURE_VERSIONS[-1]
BASE_WIDTH = 160
_L3, _E3, _S3 = np.array([1.0, 2.0, 1.0]), np.array([-1.0, 0.0, 1.0]), np.array([-1.0, 2.0, -1.0])
_KERNELS_1D = {"L": _L3, "E": _E3, "S": _S3}
_LAWS = {f"laws_{a}{b}": np.outer(u, v) for a, u in _KERNELS_1D.items() for b, v in _KERNELS_1D.items()}
_ANGLES = (0, 30, 60, 90, 120, 150)
SCALES = (1, 3, 9)


def _filter_names() -> list[str]:
    return list(_LAWS) + [f"edge_{a}" for a in _ANGLES] + ["cb", "cr"]


EDGE_PERCENTILES = (80, 90, 95)
CONTEXT_SIGMAS_PX = (1, 2, 4, 8, 16)  # base pixels
CENTRE_SURROUND = ((2, 8), (4, 16))


def _context_names() -> list[str]:
    return (
        [f"edge_dist_p{q}" for q in EDGE_PERCENTILES]
        + [f"fg_g{s}" for s in CONTEXT_SIGMAS_PX]
        + [f"grad_g{s}" for s in CONTEXT_SIGMAS_PX]
        + [f"fg_cs{a}_{b}" for a, b in CENTRE_SURROUND]
    )


def image_feature_names(version: str = IMAGE_FEATURE_VERSION) -> list[str]:
    """The feature names of ``version`` (:data:`IMAGE_FEATURE_VERSIONS`), in column order."""
    if version not in IMAGE_FEATURE_VERSIONS:
        raise ValueError(f"unknown image feature version {version!r}; known: {', '.join(IMAGE_FEATURE_VERSIONS)}")
    names = [f"{n}_s{s}" for s in SCALES for n in _filter_names()]
    return names if version == IMAGE_FEATURE_VERSIONS[0] else names + _context_names()


def _base(rgb: np.ndarray) -> np.ndarray:
    h, w = rgb.shape[:2]
    bw = min(BASE_WIDTH, w)
    bh = max(1, round(h * bw / w))
    return np.asarray(Image.fromarray(rgb).resize((bw, bh), Image.BOX), dtype=np.float64) / 255.0


def _responses(img: np.ndarray) -> list[np.ndarray]:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    y = 0.299 * r + 0.587 * g + 0.114 * b
    cb, cr = b - y, r - y
    out = [np.abs(ndimage.convolve(y, k, mode="nearest")) for k in _LAWS.values()]
    gx = ndimage.gaussian_filter(y, 1.0, order=(0, 1), mode="nearest")
    gy = ndimage.gaussian_filter(y, 1.0, order=(1, 0), mode="nearest")
    out += [np.abs(np.cos(np.radians(a)) * gx + np.sin(np.radians(a)) * gy) for a in _ANGLES]
    out += [cb, cr]
    return [ndimage.uniform_filter(o, 3, mode="nearest") for o in out]


def _zoom_linear(image: np.ndarray, zoom: tuple[float, float]) -> np.ndarray:
    """``scipy.ndimage.zoom(image, zoom, order=1, mode="nearest")`` of a 2-D float64 image, the same values bit for
    bit (its output shape, its coordinates ``k (n_in - 1) / (n_out - 1)``, its weights ``1 - t`` and ``1 - (1 - t)``
    and its sum order), compiled."""
    shape = tuple(int(round(n * z)) for n, z in zip(image.shape, zoom, strict=True))
    return _zoom_linear_compiled(np.ascontiguousarray(image, dtype=np.float64), shape[0], shape[1])


@compiled
def _zoom_linear_compiled(image, out_h, out_w):
    h, w = image.shape
    zy = (h - 1) / (out_h - 1) if out_h > 1 else 1.0
    zx = (w - 1) / (out_w - 1) if out_w > 1 else 1.0
    out = np.empty((out_h, out_w))
    for i in range(out_h):
        cy = i * zy
        y0 = int(np.floor(cy))
        wy0 = 1.0 - (cy - y0)
        wy1 = 1.0 - wy0
        ya, yb = min(max(y0, 0), h - 1), min(max(y0 + 1, 0), h - 1)
        for j in range(out_w):
            cx = j * zx
            x0 = int(np.floor(cx))
            wx0 = 1.0 - (cx - x0)
            wx1 = 1.0 - wx0
            xa, xb = min(max(x0, 0), w - 1), min(max(x0 + 1, 0), w - 1)
            t = 0.0
            t += image[ya, xa] * wy0 * wx0
            t += image[ya, xb] * wy0 * wx1
            t += image[yb, xa] * wy1 * wx0
            t += image[yb, xb] * wy1 * wx1
            out[i, j] = t
    return out


def _context(base: np.ndarray) -> list[np.ndarray]:
    """The context maps of version 2 (module docstring) of the base image ``(h, w, 3)`` in [0, 1]."""
    y = 0.299 * base[..., 0] + 0.587 * base[..., 1] + 0.114 * base[..., 2]
    grad = np.hypot(
        ndimage.gaussian_filter(y, 1.0, order=(0, 1), mode="nearest"),
        ndimage.gaussian_filter(y, 1.0, order=(1, 0), mode="nearest"),
    )
    out = []
    for q in EDGE_PERCENTILES:
        edges = grad > np.percentile(grad, q)
        dist = ndimage.distance_transform_edt(~edges) if edges.any() else np.full(y.shape, float(max(y.shape)))
        out.append(np.log1p(dist))
    border = np.concatenate([base[0], base[-1], base[:, 0], base[:, -1]])
    fg = np.linalg.norm(base - np.median(border, axis=0), axis=2)
    smooth_fg = {s: ndimage.gaussian_filter(fg, s, mode="nearest") for s in CONTEXT_SIGMAS_PX}
    out += [smooth_fg[s] for s in CONTEXT_SIGMAS_PX]
    out += [ndimage.gaussian_filter(grad, s, mode="nearest") for s in CONTEXT_SIGMAS_PX]
    out += [smooth_fg[a] - smooth_fg[b] for a, b in CENTRE_SURROUND]
    return out


def image_feature_maps(rgb: np.ndarray) -> np.ndarray:
    """Feature maps ``(66, h, w)`` of the current version (:func:`image_feature_names`; version 1's are the first
    51) on the base grid (``w`` = :data:`BASE_WIDTH`) of an ``(H, W, 3)`` uint8 image."""
    base = _base(rgb)
    h, w = base.shape[:2]
    maps = []
    for s in SCALES:
        if s == 1:
            img = base
        else:
            img = np.stack([ndimage.uniform_filter(base[..., c], s, mode="nearest")[::s, ::s] for c in range(3)], -1)
        for resp in _responses(img):
            if s != 1:
                resp = _zoom_linear(resp, (h / resp.shape[0], w / resp.shape[1]))[:h, :w]
            maps.append(resp)
    maps += _context(base)
    return np.stack(maps)


def sample_maps(maps: np.ndarray, uv: np.ndarray, image_shape: tuple[int, int]) -> np.ndarray:
    """Features ``(N, F)`` at pixel coordinates ``uv`` ``(N, 2)`` of the original image (nearest base pixel)."""
    h, w = maps.shape[1:]
    H, W = image_shape
    u = np.clip(np.round(uv[:, 0] * w / W - 0.5 * (1 - w / W)).astype(int), 0, w - 1)
    v = np.clip(np.round(uv[:, 1] * h / H - 0.5 * (1 - h / H)).astype(int), 0, h - 1)
    return maps[:, v, u].T
