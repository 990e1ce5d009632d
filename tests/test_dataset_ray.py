"""``grasp-opt dataset --engine ray``: the same shards, labels, resume and progress as the local engine."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics.errors import RobotNotFoundError
from sim.dataset import DatasetConfig, generate_dataset
from sim.dataset_engines import ENGINES, make_engine
from sim.errors import SimError

# what must not depend on the engine: every per-grasp label and decision of a shard
COMPARED = (
    "theta",
    "transform_hand_to_world",
    "success",
    "robust",
    "strict",
    "reason",
    "source",
    "object_class",
    "scene_seed",
    "feasible",
)


def _shards(folder) -> dict[str, dict]:
    return {p.name: dict(np.load(p)) for p in sorted(folder.glob("shard_*.npz"))}


def test_engines_registry_and_refusals(monkeypatch):
    assert sorted(ENGINES) == ["local", "ray"]
    with pytest.raises(SimError, match="unknown dataset engine 'spark'"):
        make_engine("spark")
    with pytest.raises(SimError, match="--address joins a Ray cluster"):
        make_engine("local", address="auto")
    monkeypatch.setitem(__import__("sys").modules, "ray", None)  # as if ray were not installed
    with pytest.raises(SimError, match=r"pip install \"grasp-opt\[ray\]\""):
        make_engine("ray")


def test_ray_engine_gives_the_local_labels_and_resumes(tmp_path, capsys):
    ray = pytest.importorskip("ray", reason='Ray is not installed (pip install "grasp-opt[ray]")')
    cfg = DatasetConfig(
        robot="katana_gripper", scenes=2, per_scene=3, workers=1, sample_attempts=30, explore_per_success=1
    )
    local = generate_dataset(cfg, tmp_path / "local")
    assert local["trials"] >= 1  # grasps to compare
    capsys.readouterr()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        on_ray = generate_dataset(cfg, tmp_path / "ray", engine="ray")
        err = capsys.readouterr().err
        assert "ray engine" in err and "[dataset] 2/2 scenes" in err  # the same progress lines
        assert on_ray == local
        a, b = _shards(tmp_path / "local"), _shards(tmp_path / "ray")
        assert sorted(a) == sorted(b) and len(a) == 2
        for name in a:
            for key in COMPARED:
                np.testing.assert_array_equal(a[name][key], b[name][key], err_msg=f"{name} {key}")
            np.testing.assert_allclose(a[name]["lift"], b[name]["lift"], atol=1e-9)
        # resume: only the scene whose shard is missing runs again
        shards = sorted((tmp_path / "ray").glob("shard_*.npz"))
        shards[0].unlink()
        mtime = shards[1].stat().st_mtime_ns
        again = generate_dataset(cfg, tmp_path / "ray", engine="ray")
        assert again == local and shards[1].stat().st_mtime_ns == mtime and shards[0].is_file()
        assert "1 of 2 scenes to label" in capsys.readouterr().err
        assert len((tmp_path / "ray" / "trials.jsonl").read_text().splitlines()) == 3
        # a scene's error comes back as itself, as on the local engine
        with pytest.raises(RobotNotFoundError, match="unknown robot 'nope'"):
            generate_dataset(DatasetConfig(robot="nope", scenes=1), tmp_path / "bad", engine="ray")
        assert ray.is_initialized()  # an instance the caller started is left to the caller
    finally:
        ray.shutdown()
    assert not ray.is_initialized()


def test_ctrl_c_ends_a_ray_run_cleanly(tmp_path):
    """As on the local engine (tests/test_dataset_interrupt.py): SIGINT to the command's process group once a
    scene is done stops the tasks and the Ray instance, exit 130, one line, no traceback."""
    import os
    import signal
    import subprocess
    import sys
    import threading
    from pathlib import Path

    pytest.importorskip("ray", reason='Ray is not installed (pip install "grasp-opt[ray]")')
    out = tmp_path / "data"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    cmd = [sys.executable, "-m", "grasp_opt_cli.main", "dataset", "--robot", "katana_gripper", "--out", str(out),
           "--trials", "3", "--per-scene", "1", "--workers", "2", "--engine", "ray"]  # fmt: skip
    # a terminal's Ctrl-C: SIGINT at its default, whatever this process inherited (a parallel test runner's
    # workers ignore it, and an ignored signal stays ignored across exec)
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    timer = threading.Timer(240, lambda: os.killpg(proc.pid, signal.SIGKILL))
    timer.start()
    err = ""
    try:
        for line in proc.stderr:
            err += line
            if "[dataset] 1/3 scenes" in line:
                os.killpg(proc.pid, signal.SIGINT)
        assert proc.wait() == 130, err
    finally:
        timer.cancel()
        proc.stderr.close()
    assert "Traceback" not in err and "[dataset] 2/3" not in err
    assert err.strip().splitlines()[-1].startswith("[dataset] interrupted: 1 of 3 scenes are labelled in")
    # no half-written shard; the logged scene's shard is there, and a second worker may have written its own just
    # before the interrupt (not logged: a rerun labels that scene again and replaces the shard atomically)
    assert not list(out.glob("*.tmp.npz")) and 1 <= len(list(out.glob("shard_*.npz"))) <= 2
