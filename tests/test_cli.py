"""The ``grasp-opt`` command: robots, render-robot, objects, demo (the README's main job), error exits."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from grasp_opt_cli.main import main


def test_robots_lists_names_dimensions_and_joints(capsys):
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    assert "katana_gripper" in out and "theta dimension: 6" in out
    assert "wam_barrett" in out and "theta dimension: 11" in out and "bh_f1_dist x0.344" in out


def test_render_robot_and_objects_write_pngs(tmp_path):
    assert (
        main(["render-robot", "katana_gripper", "--out", str(tmp_path / "k.png"), "--width", "160", "--height", "120"])
        == 0
    )
    img = Image.open(tmp_path / "k.png")
    colours = np.unique(np.asarray(img).reshape(-1, 3), axis=0)
    assert img.size == (160, 120) and len(colours) > 20  # a picture, not a blank
    assert main(["objects", "--out", str(tmp_path / "o.png")]) == 0
    assert Image.open(tmp_path / "o.png").size[0] > 800


def test_unknown_robot_exits_with_a_clear_message(capsys, tmp_path):
    assert main(["render-robot", "no_such_robot", "--out", str(tmp_path / "x.png")]) == 2
    assert "katana_gripper" in capsys.readouterr().err


@pytest.mark.parametrize("robot,scene", [("wam_barrett", "clutter_kitchen"), ("katana_gripper", "single")])
def test_demo_runs_end_to_end(robot, scene, tmp_path, capsys):
    out = tmp_path / "demo.png"
    assert main(["demo", "--robot", robot, "--scene", scene, "--seed", "1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "timings [s]" in text and ("execution (arm mode)" in text or "no grasp" in text)
    assert Image.open(out).size[0] > 600


def _subparsers():
    from grasp_opt_cli.main import build_parser

    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return parser, action.choices


def test_top_level_help_is_for_users(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "Grasp synthesis from a partial point cloud" in out and "grasp-opt demo --out demo.png" in out
    assert "cmd_" not in out and "entry point" not in out  # no developer docstring
    _, subs = _subparsers()
    for name in subs:
        assert name in out


def test_every_option_has_help_and_shows_its_default():
    _, subs = _subparsers()
    assert {"robots", "render-robot", "objects", "dataset", "train", "demo", "view"} <= set(subs)
    for name, sub in subs.items():
        text = sub.format_help()
        for a in sub._actions:
            if isinstance(a, argparse._HelpAction):
                continue
            assert a.help, f"{name} {a.option_strings or a.dest} has no help"
            empty = a.default is None or a.default is False or a.default == ""
            if a.option_strings and not a.required and not empty:
                assert "default" in sub._get_formatter()._get_help_string(a), f"{name} {a.option_strings}"
        assert "(default: None)" not in text and "(default: )" not in text


@pytest.mark.parametrize(
    "argv",
    [
        ["demo", "--seed", "-1"],
        ["objects", "--seed", "-3"],
        ["view", "--seed", "-1"],
        ["train", "--data", "x", "--out", "y", "--seed", "-1"],
        ["dataset", "--robot", "katana_gripper", "--out", "x", "--trials", "5", "--seed", "-2"],
    ],
)
def test_a_negative_seed_is_one_line_and_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--seed must be a non-negative number" in err and "Traceback" not in err


def test_zero_trials_is_refused(capsys):
    assert main(["dataset", "--robot", "katana_gripper", "--out", "x", "--trials", "0"]) == 2
    assert "--trials must be a positive number" in capsys.readouterr().err


def _osmesa_missing() -> bool:
    import ctypes.util

    return ctypes.util.find_library("OSMesa") is None


@pytest.mark.parametrize(
    ("backend", "when"),
    [
        ("no_such_backend", "import"),  # import fails
        ("glfw", "renderer"),  # the context fails without a display
        pytest.param("osmesa", "renderer", marks=pytest.mark.skipif(not _osmesa_missing(), reason="OSMesa installed")),
    ],
)
def test_a_missing_gl_backend_is_a_readable_message(backend, when, tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["MUJOCO_GL"] = backend
    cmd = [sys.executable, "-m", "grasp_opt_cli.main", "render-robot", "katana_gripper", "--out",
           str(tmp_path / "x.png"), "--width", "64", "--height", "48"]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1
    assert f"MuJoCo cannot render with MUJOCO_GL={backend}" in proc.stderr
    assert "MUJOCO_GL=egl" in proc.stderr and "libosmesa6" in proc.stderr and "glfw with a display" in proc.stderr
    if backend == "osmesa":  # was PyOpenGL's NullFunctionError traceback
        assert (
            "MUJOCO_GL=osmesa needs the OSMesa library: apt-get install libosmesa6, or use MUJOCO_GL=egl" in proc.stderr
        )


def test_demo_takes_the_prior_by_name(tmp_path, capsys):
    out = tmp_path / "demo.png"
    argv = ["demo", "--robot", "katana_gripper", "--scene", "single", "--seed", "2", "--model", "heuristic", "--out"]
    assert main([*argv, str(out)]) == 0
    assert out.is_file()


def _one_line_error(capsys, argv, *expected):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for text in expected:
        assert text in err, err


def test_out_is_checked_before_any_work(tmp_path, capsys):
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("")
    # a folder: was "wrote adir" with adir.png written beside it (demo) or a PIL traceback (render-robot)
    _one_line_error(
        capsys,
        ["render-robot", "katana_gripper", "--out", str(tmp_path / "adir")],
        f"--out {tmp_path / 'adir'} is a folder; name the .png file to write",
    )
    _one_line_error(capsys, ["demo", "--out", str(tmp_path / "adir")], "is a folder")
    _one_line_error(capsys, ["objects", "--out", str(tmp_path / "gallery")], "must name a .png file")
    _one_line_error(capsys, ["train", "--data", "d", "--out", str(tmp_path / "adir")], "name the .json file")
    # under a file, or where no file can be made: refused before the episode runs (no scene is built)
    _one_line_error(
        capsys,
        ["demo", "--out", str(tmp_path / "afile" / "d.png")],
        f"cannot write --out {tmp_path / 'afile' / 'd.png'}: {tmp_path / 'afile'} is a file",
    )
    if Path("/proc/self").is_dir():  # not writable, even for root
        _one_line_error(capsys, ["demo", "--out", "/proc/grasp-opt/d.png"], "cannot write --out /proc/grasp-opt/d.png")
    _one_line_error(
        capsys,
        ["dataset", "--robot", "katana_gripper", "--out", str(tmp_path / "afile"), "--trials", "2"],
        "is a file; the dataset is a folder",
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir", "afile"]  # nothing written


def test_zero_workers_is_refused(capsys):
    _one_line_error(
        capsys,
        ["dataset", "--robot", "katana_gripper", "--out", "x", "--trials", "2", "--workers", "0"],
        "--workers must be a positive number; got 0",
    )


def test_dataset_size_and_planner_source_are_checked_before_any_scene(tmp_path, capsys):
    base = ["dataset", "--robot", "katana_gripper", "--out", str(tmp_path / "d")]
    _one_line_error(capsys, base, "give the size as --scenes N or as --trials N")
    _one_line_error(capsys, [*base, "--scenes", "2", "--trials", "6"], "give the size as --scenes N or as --trials N")
    _one_line_error(capsys, [*base, "--scenes", "0"], "--scenes must be a positive number; got 0")
    _one_line_error(capsys, [*base, "--scenes", "1", "--source", "planner"], "give the model (--model MODEL.json")
    _one_line_error(
        capsys,
        [*base, "--trials", "6", "--source", "planner", "--model", "grasp_opt/models/katana_gripper.json"],
        "with --source planner give --scenes N",
    )
    _one_line_error(capsys, [*base, "--scenes", "1", "--model", "grasp_opt/models/katana_gripper.json"], "drop --model")
    assert not list((tmp_path / "d").glob("shard_*.npz"))  # refused before any scene ran


def test_a_binary_model_file_is_a_clear_error(tmp_path, capsys):
    (tmp_path / "model.json").write_bytes(bytes(range(256)) * 4)  # was UnicodeDecodeError's traceback
    _one_line_error(
        capsys,
        ["demo", "--model", str(tmp_path / "model.json"), "--out", str(tmp_path / "d.png")],
        "model.json: not a model file (binary data, not JSON text, at byte 128)",
    )


def test_render_robot_on_a_folder_with_a_missing_mesh_is_the_robot_folder_error(tmp_path, capsys):
    import shutil

    import robots

    folder = tmp_path / "katana"
    shutil.copytree(robots.robot_folder("katana_gripper"), folder)
    model = folder / "katana_gripper.xml"
    model.write_text(
        model.read_text().replace("<worldbody>", '<asset><mesh name="m" file="palm.stl"/></asset><worldbody>', 1)
    )
    _one_line_error(
        capsys,
        ["render-robot", str(folder), "--out", str(tmp_path / "k.png")],
        "1 asset file(s) missing: palm.stl (<mesh name='m'>, looked for at",
    )


RUN_WITHOUT_SIMULATOR = """
import contextlib
import io
import json

from grasp_opt_cli.main import main

results = {}
for argv in (["robots"], ["demo", "--out", sys.argv[1] + "/d.png"], ["objects", "--out", sys.argv[1] + "/o.png"],
             ["dataset", "--robot", "katana_gripper", "--out", sys.argv[1] + "/data", "--trials", "1"],
             ["render-robot", "katana_gripper", "--out", sys.argv[1] + "/r.png"]):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(argv)
    results[argv[0]] = [rc, err.getvalue()]
print(json.dumps(results))
"""


def test_the_simulator_commands_name_the_install_where_mujoco_is_missing(tmp_path, block_simulator):
    """Where only the planner is installed, the commands that run the simulator stop with one line naming
    ``pip install "grasp-opt[sim]"``; ``robots`` (the planner's own) works."""
    proc = subprocess.run(
        [sys.executable, "-c", block_simulator + RUN_WITHOUT_SIMULATOR, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = __import__("json").loads(proc.stdout.strip().splitlines()[-1])
    assert results.pop("robots") == [0, ""]
    for command, (rc, err) in results.items():
        assert rc == 2, (command, err)
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert err.startswith(f"grasp-opt {command}: error: grasp-opt {command} needs the Python package 'mujoco'")
        assert 'pip install "grasp-opt[sim]"' in err
    assert not list(tmp_path.rglob("*.*"))  # no picture, no shard


def test_a_closed_pipe_ends_quietly():
    """`grasp-opt robots | head`: the reader goes away; the command stops with the shell's SIGPIPE code, no
    traceback."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "grasp_opt_cli.main", "robots"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    proc.stdout.close()  # before the command writes its first line
    err = proc.stderr.read()
    assert proc.wait() == 141 and "Traceback" not in err, err


def test_checking_out_creates_nothing(tmp_path):
    """The --out check runs before the simulator is looked for: a refused command leaves no empty folder."""
    from grasp_opt_cli.main import _check_out

    assert _check_out("dataset", str(tmp_path / "new" / "data")) is None
    assert _check_out("demo", str(tmp_path / "other" / "demo.png")) is None
    assert not (tmp_path / "new").exists() and not (tmp_path / "other").exists()
