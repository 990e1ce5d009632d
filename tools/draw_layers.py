"""Draw grasp_opt's layers and the imports between its stages into docs/layers.png.

    python tools/draw_layers.py            # writes docs/layers.png

The layers and the import graph are those that tests/test_layers.py checks (it is imported from there), so
the picture shows the code as it is: one box per stage (sub-package or top-level module group), bottom to
top, and one arrow per pair of stages where a module of one imports a module of the other.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO))
import test_layers  # noqa: E402


def _stages() -> dict[str, tuple[tuple[str, ...], tuple[float, float]]]:
    """One box per layer of tests/test_layers.py (two side by side where a layer has two sides): its label,
    its module prefixes and its centre (x, y)."""
    out = {}
    for y, layer in enumerate(test_layers.LAYERS):
        sides: list[list[str]] = [[]]
        for prefix in layer:
            sides.append([]) if prefix == "|" else sides[-1].append(prefix)
        for k, side in enumerate(sides):
            label = ", ".join(p.removeprefix("grasp_opt.") for p in side)
            x = 0.5 if len(sides) == 1 else 0.28 + 0.44 * k / (len(sides) - 1)
            out["grasp_opt (public API)" if side == ["grasp_opt"] else label] = (tuple(side), (x, float(y)))
    return out


STAGES = _stages()


def stage_of(module: str) -> str:
    best, found = -1, ""
    for label, (prefixes, _) in STAGES.items():
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and len(p) > best:
                best, found = len(p), label
    return found


def stage_edges() -> set[tuple[str, str]]:
    edges = set()
    for mod, targets in test_layers._graph().items():
        for t in targets:
            a, b = stage_of(mod), stage_of(t)
            if a != b:
                edges.add((a, b))
    return edges


def main(out: Path = REPO / "docs" / "layers.png") -> Path:
    fig, ax = plt.subplots(figsize=(7.5, 7.5))
    w, h = 0.34, 0.42
    for label, (_, (x, y)) in STAGES.items():
        n = sum(1 for m in test_layers.MODULES if stage_of(m) == label)
        box = FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.02", fc="#e8eaf6", ec="#3949ab")
        ax.add_patch(box)
        ax.text(x, y, f"{label}\n({n} modules)", ha="center", va="center", fontsize=9)
    for a, b in sorted(stage_edges()):
        (xa, ya), (xb, yb) = STAGES[a][1], STAGES[b][1]
        if abs(ya - yb) == 1 and abs(xa - xb) < 0.3:  # neighbouring layers: straight down
            start, end, rad = (xa + 0.02 * (xb - xa), ya - h / 2), (xb, yb + h / 2), 0.0
        else:  # farther: an arc along the right edge (the left one for a box on the left)
            side = -1.0 if xa < 0.45 else 1.0
            start, end = (xa + side * w / 2, ya - 0.08), (xb + side * w / 2, yb + 0.08)
            rad = -0.12 * side * min(abs(ya - yb), 4) / 4 - 0.05 * side
        arrow = FancyArrowPatch(
            start,
            end,
            arrowstyle="-|>",
            mutation_scale=10,
            color="#555",
            lw=0.8,
            connectionstyle=f"arc3,rad={rad}",
            alpha=0.6,
        )
        ax.add_patch(arrow)
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.5, len(test_layers.LAYERS) - 0.5)
    ax.axis("off")
    ax.set_title("grasp_opt by stage: every import points down (tests/test_layers.py)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


if __name__ == "__main__":
    print(main())
