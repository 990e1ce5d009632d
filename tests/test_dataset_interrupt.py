"""Ctrl-C ends ``grasp-opt dataset`` cleanly: the workers stop, nothing half-written stays, one line says how to
resume, exit code 130; the rerun resumes (docs/bad_inputs.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _run_until(out: Path, marker: str, timeout: float = 180.0) -> tuple[int, str, bool]:
    """Start ``grasp-opt dataset`` (3 Katana scenes, 2 workers) in its own process group, send SIGINT to the
    whole group (as a terminal's Ctrl-C does) once a stderr line holds ``marker``; the exit code, the whole
    stderr and whether the signal was sent."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    cmd = [sys.executable, "-m", "grasp_opt_cli.main", "dataset", "--robot", "katana_gripper", "--out", str(out),
           "--trials", "3", "--per-scene", "1", "--workers", "2"]  # fmt: skip
    # a terminal's Ctrl-C: SIGINT at its default, whatever this process inherited (a parallel test runner's
    # workers ignore it, and an ignored signal stays ignored across exec)
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    timer = threading.Timer(timeout, lambda: os.killpg(proc.pid, signal.SIGKILL))
    timer.start()
    lines, sent = [], False
    try:
        for line in proc.stderr:
            lines.append(line)
            if marker in line and not sent:
                os.killpg(proc.pid, signal.SIGINT)
                sent = True
        return proc.wait(), "".join(lines), sent
    finally:
        timer.cancel()
        proc.stdout.close()
        proc.stderr.close()


def test_ctrl_c_ends_a_dataset_run_cleanly_and_the_rerun_resumes(tmp_path):
    out = tmp_path / "data"
    code, err, sent = _run_until(out, "[dataset] 1/3 scenes")  # one scene done, two in flight
    assert sent and code == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err  # no worker's (nor the parent's) traceback
    last = err.strip().splitlines()[-1]
    assert last == (
        f"[dataset] interrupted: 1 of 3 scenes are labelled in {out} (the scenes in flight were "
        "discarded); run the same command again to resume"
    )
    assert "[dataset] 2/3" not in err  # the workers were stopped, not waited for
    assert not list(out.glob("*.tmp.npz"))  # no half-written shard
    shards = sorted(out.glob("shard_*.npz"))
    assert len(shards) == 1 and len(np.load(shards[0])["success"]) >= 1  # the finished scene, whole
    assert len((out / "trials.jsonl").read_text().splitlines()) == 1
    # the rerun resumes with the two scenes left (interrupted again as soon as it says so)
    code, err, sent = _run_until(out, "scenes to label")
    assert sent and code == 130 and "[dataset] 2 of 3 scenes to label" in err, err
    assert "Traceback" not in err and sorted(out.glob("shard_*.npz")) == shards
