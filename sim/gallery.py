"""``grasp-opt objects``: a gallery of every object class, one rendered tile per class."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sim.mjcf import MjcfBuilder
from sim.objects import CLASSES, NOVEL_CLASSES, TRAINING_CLASSES, make_object
from sim.render import OrbitCamera, render_rgb

__all__ = ["render_gallery"]


def _tile(cls: str, seed: int, size: int = 240) -> tuple[np.ndarray, str]:
    import mujoco

    obj = make_object(cls, seed)
    b = MjcfBuilder(f"gallery_{cls}")
    b.add_table((0.4, 0.4, 0.02), (0.0, 0.0, 0.0), rgba=(0.85, 0.85, 0.8, 1.0))
    for a in obj.mjcf_assets("obj"):
        b.add_asset(a)
    b.add_xml(obj.mjcf_body("obj", (0.0, 0.0, obj.half_height + 0.001), (1, 0, 0, 0)))
    b.add_default_lights()
    model = mujoco.MjModel.from_xml_string(b.to_xml())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    ext = max(obj.extents)
    cam = OrbitCamera((0.0, 0.0, obj.half_height), distance=2.2 * ext + 0.1, azimuth=135.0, elevation=-30.0)
    img = render_rgb(model, data, cam, size, size)
    label = f"{cls} ({obj.size_class}, {obj.mass:.2f} kg, {max(obj.extents) * 100:.0f} cm)"
    return img, label


def render_gallery(out: str | Path, seed: int = 0) -> Path:
    """Write a PNG grid: the training classes, then the 13 novel classes, then the scene extras."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    order = (
        list(TRAINING_CLASSES) + list(NOVEL_CLASSES) + [c for c in CLASSES if c not in TRAINING_CLASSES + NOVEL_CLASSES]
    )
    cols = 6
    rows = int(np.ceil(len(order) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(cols * 2.6, rows * 2.8))
    for ax in axes.ravel():
        ax.axis("off")
    for ax, cls in zip(axes.ravel(), order, strict=False):
        img, label = _tile(cls, seed)
        ax.imshow(img)
        kind = "training" if cls in TRAINING_CLASSES else ("novel" if cls in NOVEL_CLASSES else "extra")
        ax.set_title(f"[{kind}] {label}", fontsize=7)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
