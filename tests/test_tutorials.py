"""The tutorials run: every ``python`` and ``bash`` code block of each page in docs/tutorials/, in order, in a
fresh temporary folder, as a reader would type them.

Python blocks share one namespace per page, or per part (below): a later block uses what an earlier one made.
They run in this process, with the repository on ``sys.path``; ``bash`` blocks run with ``bash -euo pipefail``
in the same folder, with this interpreter's ``bin/`` first on ``PATH`` (``python``, ``grasp-opt``) and the
repository on ``PYTHONPATH`` (the ``benchmarks`` folder of a clone, as from its root). Blocks fenced as
``console`` or ``text`` are shown, not run (long commands such as the full benchmarks); a tutorial, and each of
its parts, must hold at least one executed block.

A page may be cut into parts by a line ``<!-- tutorial-test: new part -->`` (an HTML comment: not shown on the
site). Each part is a test of its own, run as above in its own fresh folder and namespace, so that a parallel
test run spreads a long page over its workers: a part must stand alone (its own imports, no file an earlier
part wrote), as a reader starting at that section would type it.

Each part's wall time is printed (``pytest -s``); the pages are sized to a few tens of seconds of CPU on
the 2-core reference machine.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TUTORIALS = sorted((ROOT / "docs" / "tutorials").glob("*.md"))
BLOCK = re.compile(r"^```(python|bash)[^\n]*\n(.*?)^```", flags=re.S | re.M)
PART = re.compile(r"^<!-- tutorial-test: new part -->$", flags=re.M)


def code_blocks(page: Path) -> list[tuple[str, str, int]]:
    """The executed blocks of ``page``: (language, code, line number of the fence), in page order."""
    return [block for part in parts(page) for block in part]


def parts(page: Path) -> list[list[tuple[str, str, int]]]:
    """The executed blocks of ``page`` per part (cut at each ``<!-- tutorial-test: new part -->`` line)."""
    text = page.read_text()
    cuts = [0, *(m.start() for m in PART.finditer(text)), len(text)]
    blocks = [(m.group(1), m.group(2), text.count("\n", 0, m.start()) + 1, m.start()) for m in BLOCK.finditer(text)]
    return [[b[:3] for b in blocks if start <= b[3] < end] for start, end in zip(cuts, cuts[1:], strict=False)]


PARTS = [(page, k) for page in TUTORIALS for k in range(len(parts(page)))]


def test_there_are_tutorials():
    names = {p.stem for p in TUTORIALS}
    assert {"own_depth_frame", "own_robot", "sampling_vs_refinement", "dataset_and_training", "benchmarks"} <= names


@pytest.mark.parametrize(
    ("page", "part"), PARTS, ids=[p.stem if len(parts(p)) == 1 else f"{p.stem}-part{k + 1}" for p, k in PARTS]
)
def test_tutorial_runs(page, part, tmp_path, monkeypatch):
    blocks = parts(page)[part]
    assert blocks, f"{page.name} part {part + 1} has no python or bash block to run"
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(ROOT))  # `import benchmarks`, as from the root of a clone
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH", "")) if p)
    env.setdefault("MUJOCO_GL", "egl")
    namespace: dict = {"__name__": "__tutorial__"}
    t0 = time.perf_counter()
    for lang, code, line in blocks:
        where = f"{page.relative_to(ROOT)}:{line}"
        if lang == "python":
            exec(compile(code, where, "exec"), namespace)
        else:
            run = subprocess.run(
                ["bash", "-euo", "pipefail", "-c", code],
                cwd=tmp_path,
                env=env,
                capture_output=True,
                text=True,
                timeout=600,
            )
            assert run.returncode == 0, f"{where}: exit {run.returncode}\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
    print(f"\n{page.name} part {part + 1}: {len(blocks)} blocks in {time.perf_counter() - t0:.1f} s")
