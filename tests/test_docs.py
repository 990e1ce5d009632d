"""The documentation's code runs, its links stay inside it, the site builds with ``mkdocs build --strict``
and its API pages hold every public name; the README's robot table matches the registry.

The tutorials (docs/tutorials/) are run by tests/test_tutorials.py; here the top-level pages' ``python``
blocks run, each block on its own.
"""

from __future__ import annotations

import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

import robots

ROOT = Path(__file__).resolve().parent.parent
DOCS_DIR = ROOT / "docs"
DOCS = sorted(DOCS_DIR.glob("*.md"))
ALL_PAGES = sorted(DOCS_DIR.rglob("*.md"))
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
API_PACKAGES = ("grasp_opt", "kinematics", "sim")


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


def _links(page: Path) -> list[str]:
    text = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.S | re.M)  # not inside code blocks
    return LINK.findall(text)


@pytest.mark.parametrize("page", ALL_PAGES, ids=lambda p: str(p.relative_to(DOCS_DIR)))
def test_links_stay_inside_the_docs(page):
    """Relative links resolve to files under docs/; nothing points outside the repository's docs (no web
    address, no ../ out of docs/, no DESIGN.md or shared/ folder)."""
    for target in _links(page):
        assert not re.match(r"^[a-z]+:", target), f"{page.name}: link {target!r} leaves the repository"
        path = target.split("#", 1)[0]
        if not path:
            continue  # an anchor on the same page
        resolved = (page.parent / path).resolve()
        assert resolved.is_relative_to(DOCS_DIR), f"{page.name}: link {target!r} points outside docs/"
        assert resolved.is_file(), f"{page.name}: link {target!r} names no file"
    text = page.read_text()
    assert "DESIGN.md" not in text and "../shared" not in text, f"{page.name} refers to a file outside the repository"


def test_every_api_page_is_in_the_nav():
    nav = (ROOT / "mkdocs.yml").read_text()
    for page in ALL_PAGES:
        rel = str(page.relative_to(DOCS_DIR))
        assert rel in nav, f"{rel} is not in mkdocs.yml's nav"


@pytest.fixture(scope="module")
def built_site(tmp_path_factory):
    """``mkdocs build --strict`` into a temporary folder (about 5-10 s): broken links, unknown references and
    docstring warnings fail it."""
    pytest.importorskip("mkdocs", reason="the docs extra is not installed: pip install -e '.[docs]'")
    pytest.importorskip("mkdocstrings", reason="the docs extra is not installed: pip install -e '.[docs]'")
    site = tmp_path_factory.mktemp("site")
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**__import__("os").environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert run.returncode == 0, f"mkdocs build --strict failed:\n{run.stdout[-4000:]}\n{run.stderr[-4000:]}"
    return site


def test_site_builds_strict(built_site):
    for page in ALL_PAGES:
        html = built_site / page.relative_to(DOCS_DIR).with_suffix(".html")
        assert html.is_file(), f"{html.name} was not built"
    assert (built_site / "javascripts" / "mathjax" / "tex-svg.js").is_file()  # math renders offline
    math = (built_site / "math.html").read_text()
    assert 'class="arithmatex"' in math and "mathjax/tex-svg.js" in math
    assert "cdn.jsdelivr" not in math and "unpkg.com" not in math


@pytest.mark.parametrize("package", API_PACKAGES)
def test_api_reference_holds_every_public_name(built_site, package):
    html = (built_site / "api" / f"{package}.html").read_text()
    missing = [n for n in importlib.import_module(package).__all__ if f'id="{package}.{n}"' not in html]
    assert not missing, f"api/{package}.md lacks {missing}"
    raw = re.findall(r":(?:class|func|meth|mod|data|attr|exc):<code>", html)
    assert not raw, f"api/{package}.html shows {len(raw)} raw Sphinx roles (docs/hooks/sphinx_roles.py)"


def test_make_docs_installs_the_docs_extra():
    """``make docs`` installs exactly the packages of the ``docs`` extra, and builds with --strict."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+

    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["docs"]
    makefile = (ROOT / "Makefile").read_text()
    line = re.search(r"^DOCS_PACKAGES\s*=\s*(.*)$", makefile, flags=re.M)
    assert line and re.findall(r'"([^"]+)"', line.group(1)) == extra
    assert "mkdocs build --strict" in makefile
