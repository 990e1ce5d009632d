"""The documentation's code runs, and the README's robot table matches the registry."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import robots

ROOT = Path(__file__).resolve().parent.parent
DOCS = sorted((ROOT / "docs").glob("*.md"))


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_python_blocks_run(doc):
    for block in re.findall(r"```python\n(.*?)```", doc.read_text(), flags=re.S):
        exec(compile(block, str(doc), "exec"), {})


def test_readme_lists_every_built_in_robot():
    readme = (ROOT / "README.md").read_text()
    for name in robots.robot_names():
        assert f"`{name}`" in readme


def test_readme_has_the_two_commands():
    readme = (ROOT / "README.md").read_text()
    assert "make demo" in readme and "make test" in readme
