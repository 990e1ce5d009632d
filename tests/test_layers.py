"""grasp_opt's import graph: sub-packages by pipeline stage, arrows only downwards, no circles, and no import
hidden inside a function except of an optional dependency (docs/architecture.md, "Layers")."""

from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "grasp_opt"

#: Bottom to top. A module may import its own layer and the layers below it, never one above. Modules of one
#: layer that is split by "|" may not import each other's side (refine and approach are siblings).
LAYERS: list[tuple[str, ...]] = [
    ("grasp_opt.errors", "grasp_opt.registry", "grasp_opt.jit", "grasp_opt.hand_frame"),
    ("grasp_opt.perception",),
    ("grasp_opt.score",),
    ("grasp_opt.methods",),
    ("grasp_opt.refine", "|", "grasp_opt.approach"),
    ("grasp_opt.config", "grasp_opt.plan", "grasp_opt.result", "grasp_opt.planner", "grasp_opt.warm_up"),
    ("grasp_opt.pictures",),
    ("grasp_opt",),  # the package's own __init__: the public API
]

#: Imports allowed inside a function: optional dependencies, loaded only when their feature is used.
OPTIONAL = {"viser", "cvxpy", "ray", "websockets", "matplotlib"}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """Ids of import nodes under ``if TYPE_CHECKING:`` (annotations only, never executed)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", getattr(node.test, "attr", None)) == "TYPE_CHECKING":
            out |= {id(n) for n in ast.walk(node) if isinstance(n, ast.Import | ast.ImportFrom)}
    return out


def _imports(path: Path) -> list[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every runtime import of ``path``."""
    tree = ast.parse(path.read_text())
    typing_only = _type_checking_nodes(tree)
    in_function = {
        id(n)
        for f in ast.walk(tree)
        if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)
        for n in ast.walk(f)
        if isinstance(n, ast.Import | ast.ImportFrom)
    }
    here = _module_name(path)
    package = here if path.name == "__init__.py" else here.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + [base]).strip(".")
            names = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        out += [(n, node.lineno, id(node) in in_function) for n in names]
    return out


MODULES = {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _resolve(name: str) -> str | None:
    """The grasp_opt module ``name`` refers to (a module, or the module a name is imported from)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {m: set() for m in MODULES}
    for mod, path in MODULES.items():
        for name, _, _ in _imports(path):
            target = _resolve(name) if name.startswith("grasp_opt") else None
            if target and target != mod and not (mod.startswith(target + ".") and target in _packages()):
                graph[mod].add(target)
    return graph


def _packages() -> set[str]:
    return {m for m, p in MODULES.items() if p.name == "__init__.py"}


def _layer(mod: str) -> tuple[int, int]:
    """(layer index, side) of a module: the longest prefix named in :data:`LAYERS`."""
    best, found = -1, (-1, 0)
    for i, layer in enumerate(LAYERS):
        side = 0
        for prefix in layer:
            if prefix == "|":
                side += 1
                continue
            if (mod == prefix or mod.startswith(prefix + ".")) and len(prefix) > best:
                best, found = len(prefix), (i, side)
    assert best >= 0, f"{mod} is in no layer of tests/test_layers.py: place it (and say so in docs/architecture.md)"
    return found


def test_every_module_has_a_layer():
    for mod in MODULES:
        _layer(mod)


def test_no_upward_or_sideways_arrows():
    bad = []
    for mod, targets in _graph().items():
        (lm, sm) = _layer(mod)
        for t in targets:
            (lt, st) = _layer(t)
            if lt > lm or (lt == lm and st != sm):
                bad.append(f"{mod} (layer {lm}) imports {t} (layer {lt})")
    assert not bad, "\n".join(bad)


def test_no_import_circles():
    graph = _graph()
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    circles: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    assert not circles, f"import circles: {circles}"


def test_function_local_imports_only_for_optional_dependencies():
    bad = []
    for path in MODULES.values():
        for name, line, local in _imports(path):
            if local and name.split(".")[0] not in OPTIONAL:
                bad.append(f"{path.relative_to(ROOT.parent)}:{line} imports {name} inside a function")
    assert not bad, "\n".join(sorted(set(bad)))


@pytest.mark.parametrize("package", ["perception", "score", "methods", "refine", "approach", "pictures"])
def test_each_stage_states_its_contract(package):
    doc = ast.get_docstring(ast.parse((ROOT / package / "__init__.py").read_text())) or ""
    assert "Contract" in doc, f"grasp_opt/{package}/__init__.py: its docstring states no contract"


def test_fmt_skip_only_on_tables():
    """``# fmt: skip`` keeps a hand-aligned table (a literal of three or more entries over several lines)
    as written; everything else is ruff-formatted."""
    repo = ROOT.parent
    bad = []
    for top in ("grasp_opt", "kinematics", "sim", "benchmarks", "grasp_opt_cli", "tests", "tools"):
        for path in (repo / top).rglob("*.py"):
            text = path.read_text()
            if "# fmt: skip" not in text:
                continue
            ends: dict[int, list[ast.stmt]] = {}
            for node in ast.walk(ast.parse(text)):
                if isinstance(node, ast.stmt):
                    ends.setdefault(node.end_lineno, []).append(node)
            comments = [
                tok.start[0]
                for tok in tokenize.generate_tokens(io.StringIO(text).readline)
                if tok.type == tokenize.COMMENT and "fmt: skip" in tok.string
            ]
            for no in comments:
                tables = [
                    s
                    for s in ends.get(no, [])
                    if isinstance(s, ast.Assign | ast.AnnAssign)
                    and isinstance(s.value, ast.Dict | ast.List | ast.Tuple | ast.Set)
                    and len(getattr(s.value, "keys", None) or getattr(s.value, "elts", [])) >= 3
                    and s.end_lineno > s.lineno
                ]
                if not tables:
                    bad.append(f"{path.relative_to(repo)}:{no}")
    assert not bad, f"# fmt: skip on a statement that is not a table: {bad}"
