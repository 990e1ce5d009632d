"""Package contracts: grasp_opt never imports sim; kinematics imports nothing of ours; public APIs exist."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

FORBIDDEN = {"grasp_opt": {"sim", "benchmarks", "grasp_opt_cli"}, "kinematics": {"sim", "grasp_opt", "benchmarks"}}


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_dependency_direction(package):
    root = Path(__import__(package).__file__).parent
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            for n in names:
                assert n.split(".")[0] not in FORBIDDEN[package], f"{path} imports {n}"


def test_importing_grasp_opt_loads_no_simulator():
    code = "import sys, grasp_opt; assert 'sim' not in sys.modules and 'mujoco' not in sys.modules, sorted(sys.modules)"
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("module", ["grasp_opt", "kinematics", "sim"])
def test_public_api_exists(module):
    module = __import__(module)
    for name in module.__all__:
        assert hasattr(module, name), name


def test_sim_uses_only_the_public_api_of_grasp_opt():
    """sim may use the names grasp_opt exports (its public API), never its internals (docs/architecture.md)."""
    import grasp_opt

    public = set(grasp_opt.__all__)
    root = Path(__import__("sim").__file__).parent
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "grasp_opt":
                assert node.module == "grasp_opt", f"{path}:{node.lineno} imports grasp_opt internals ({node.module})"
                for alias in node.names:
                    assert alias.name in public, f"{path}:{node.lineno} imports {alias.name}, not exported by grasp_opt"
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] != "grasp_opt" or alias.name == "grasp_opt", f"{path}: {alias.name}"


def test_every_subpackage_ships_in_the_wheel():
    """pyproject's package discovery must include every sub-package (a missed one installs a broken
    package: the editable install of a developer hides it, a user's ``pip install .`` does not)."""
    import fnmatch
    import json
    import re

    repo = Path(__file__).resolve().parent.parent
    found = re.search(r"^include = (\[.*\])$", (repo / "pyproject.toml").read_text(), re.MULTILINE)
    assert found, "pyproject.toml: no [tool.setuptools.packages.find] include list"
    include = json.loads(found.group(1))  # tomllib is Python 3.11+; the list is JSON-compatible
    for top in ("grasp_opt", "grasp_opt_cli", "kinematics", "sim"):
        for init in (repo / top).rglob("__init__.py"):
            name = ".".join(init.parent.relative_to(repo).parts)
            assert any(fnmatch.fnmatchcase(name, p) for p in include), f"package {name} is not in {include}"


def test_the_simulator_is_an_extra_the_planner_does_not_import():
    """The planner's install pulls no simulator: mujoco, mink, daqp, trimesh and coacd are the ``sim`` extra (which
    the ``dev`` extra includes), and neither grasp_opt nor kinematics imports them at module level (kinematics asks
    MuJoCo's parser for a second opinion only where it is installed)."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    import re

    from sim.render import SIMULATOR_MODULES

    repo = Path(__file__).resolve().parent.parent
    project = tomllib.loads((repo / "pyproject.toml").read_text())["project"]
    name = lambda requirement: re.split(r"[<>=\[ ;]", requirement, maxsplit=1)[0]  # noqa: E731
    sim_extra = {name(r) for r in project["optional-dependencies"]["sim"]}
    assert set(SIMULATOR_MODULES) | {"trimesh", "coacd"} == sim_extra
    assert not sim_extra & {name(r) for r in project["dependencies"]}
    assert "grasp-opt[sim]" in project["optional-dependencies"]["dev"]
    for package in ("grasp_opt", "kinematics"):
        for path in Path(__import__(package).__file__).parent.rglob("*.py"):
            for node in ast.parse(path.read_text()).body:  # module level, where an import runs on import
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
                if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                    names = [node.module]
                assert not {n.split(".")[0] for n in names} & sim_extra, f"{path} imports {names}"
