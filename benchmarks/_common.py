"""What every benchmark records beside its numbers: machine, versions, config; and the JSON writer."""

from __future__ import annotations

import json
import os
import platform
import time
from importlib import metadata
from pathlib import Path

PACKAGES = ("grasp-opt", "numpy", "numba", "scipy", "pin", "coal", "casadi", "mujoco", "scikit-learn")


def environment() -> dict:
    versions = {}
    for p in PACKAGES:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = None
    return {
        "machine": {
            "platform": platform.platform(),
            "processor": platform.machine(),
            "cpu_count": os.cpu_count(),
            "python": platform.python_version(),
        },
        "versions": versions,
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }


def novel_classes(parser, arg: str | None) -> list[str]:
    """The novel classes a ``--classes`` argument names (comma-separated; every one when None); a name that is
    not a novel class is a ``parser`` error listing the known ones."""
    from sim.objects import NOVEL_CLASSES

    classes = list(NOVEL_CLASSES) if arg is None else arg.split(",")
    unknown = sorted(set(classes) - set(NOVEL_CLASSES))
    if unknown:
        parser.error(f"--classes: not novel classes: {', '.join(unknown)}; known: {', '.join(NOVEL_CLASSES)}")
    return classes


def write_json(payload: dict, out: str | Path) -> Path:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, default=float) + "\n")
    tmp.replace(out)
    return out


def median_us(fn, repeats: int) -> float:
    """Median wall time of ``fn()`` in microseconds over ``repeats`` calls (after one warm-up call)."""
    import numpy as np

    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times) * 1e6)


def save_figure(fig, out: str | Path) -> Path:
    """Lay out ``fig``, write it as a PNG (100 dpi) to ``out`` and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return Path(out)
