"""Table 1's ``targets`` option: the trials whose target the depth camera returns no depth on."""

from __future__ import annotations

import dataclasses

import pytest

from benchmarks.runner import Spec, SpecError, run_spec
from benchmarks.table1 import BENCHMARK, dark_target
from kinematics import load_robot


def test_a_dark_target_is_one_the_depth_camera_returns_no_depth_on():
    robot = load_robot("wam_barrett")
    assert dark_target(robot, "block", None, 23)  # a dark block: no range on its pixels
    assert not dark_target(robot, "block", None, 1)


def test_option_targets_dark_keeps_only_the_dark_trials(tmp_path):
    spec = Spec(
        name="dark",
        benchmark="table1",
        split="validation",
        robots=("wam_barrett",),
        methods=("geometric",),
        trials_per_unit=2,
        seed_offset=18000,  # the block scenes 2020000 (dark) and 2020001 (lit)
        out=str(tmp_path / "t1_{robot}_{method}.json"),
        options={"classes": ["block"], "targets": "dark"},
    )
    prepared = BENCHMARK.prepare(spec, "wam_barrett", ("geometric",), tmp_path / "t1.json")
    assert [seed for _, _, seed in prepared.state["trials"]] == [2020000]
    assert prepared.run_id.endswith("/targets=dark") and prepared.config["targets"] == "dark"
    with pytest.raises(SpecError, match="option targets must be one of all, dark"):
        run_spec(dataclasses.replace(spec, options={"targets": "bright"}))
