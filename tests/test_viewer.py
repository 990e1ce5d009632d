"""The browser view (grasp_opt.pictures.viewer): started on a free localhost port, read back over HTTP and its
websocket (the scene it serves: cloud, candidates, the robot's geometry, the panel)."""

from __future__ import annotations

import socket
import time
import urllib.request

import pytest

from grasp_opt import GraspResult

viser = pytest.importorskip("viser", reason="viser is not installed (pip install grasp-opt[view])")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _decode(frame: bytes) -> list[dict]:
    """One viser websocket frame -> its messages ([8 B] msgpack size, [8 B] zstd size, zstd msgpack, buffers)."""
    import msgspec
    import zstandard

    n_inner, n_comp = int.from_bytes(frame[:8], "little"), int.from_bytes(frame[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + n_comp], max_output_size=n_inner)
    return msgspec.msgpack.decode(inner)["messages"]


def _served(port: int, seconds: float = 5.0) -> tuple[bytes, list[dict]]:
    from websockets.sync.client import connect

    page = urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10).read()
    messages: list[dict] = []
    with connect(f"ws://127.0.0.1:{port}", open_timeout=10, subprotocols=[f"viser-v{viser.__version__}"]) as ws:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                frame = ws.recv(timeout=1.0)
            except TimeoutError:
                break
            messages += _decode(frame)
            if any(m.get("type") == "ReplayDoneMessage" for m in messages):
                break
    return page, messages


@pytest.fixture
def planned(recorded_plan):
    """The Katana's plan on a recorded block (tests/data/recorded)."""
    robot, obs, _, res = recorded_plan("katana_single_block_2", "paper", 5)
    return obs, res, robot


def test_the_view_serves_the_cloud_candidates_and_the_hand(planned):
    from grasp_opt.pictures.viewer import show_grasp

    obs, res, robot = planned
    assert res.ok
    port = _free_port()
    server = show_grasp(obs, res, robot, port=port, title="katana test")
    try:
        page, messages = _served(port)
    finally:
        server.stop()
    assert page.lstrip().lower().startswith(b"<!doctype html>") and b"<script" in page
    names = {m.get("name") for m in messages}
    assert {"/cloud", "/candidates", "/hand_frame", "/fingertips"} <= names
    meshes = {n for m in messages if m.get("type") == "MeshMessage" for n in [m["name"]]}
    n_finger = sum(n.startswith("/robot/finger/") for n in meshes)
    assert n_finger == int(robot.finger_geometry.sum()) and len(meshes) == len(robot.geom_model.geometryObjects)
    panel = " ".join(str(m.get("props")) for m in messages if m.get("type") == "GuiMarkdownMessage")
    assert "katana test" in panel and "**grasp** (paper)" in panel


def test_without_a_grasp_the_panel_gives_the_reason(planned):
    from grasp_opt.pictures.viewer import show_grasp

    obs, res, robot = planned
    none = GraspResult(
        "no_grasp", method="paper", reason="none of 7 sampled configurations is feasible", candidates=res.candidates
    )
    port = _free_port()
    server = show_grasp(obs, none, robot, port=port)
    try:
        _, messages = _served(port)
    finally:
        server.stop()
    assert not any(m.get("type") == "MeshMessage" for m in messages)
    panel = " ".join(str(m.get("props")) for m in messages if m.get("type") == "GuiMarkdownMessage")
    assert "**no grasp** (paper): none of 7 sampled configurations is feasible" in panel


def test_the_view_command_serves_and_stops(capsys):
    from grasp_opt_cli.main import main

    argv = ["view", "--robot", "katana_gripper", "--scene", "single", "--seed", "2", "--port", "0", "--seconds", "1"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "serving the 3-D view on http://127.0.0.1:" in out


def test_a_missing_viser_names_the_extra(monkeypatch, planned):
    import sys

    from grasp_opt import GraspOptError
    from grasp_opt.pictures.viewer import show_grasp

    obs, res, robot = planned
    monkeypatch.setitem(sys.modules, "viser", None)  # import viser -> ImportError
    with pytest.raises(GraspOptError, match=r"pip install grasp-opt\[view\]"):
        show_grasp(obs, res, robot, port=_free_port())
