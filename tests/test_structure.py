"""The shape of the tree: every module of ``app/`` imports, and ``app/`` has no import cycle.

The import graph is read from each module's *top-level* import statements (its AST, so imports hidden in
functions do not count — they are exactly what would hide a cycle). An edge ``a → b`` means module ``a``
imports ``b`` (``from .x import y`` is an edge to ``x.y`` if that is a module, else to ``x``). A module's
own ancestor packages are no edges: they are being imported already when the module runs.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
APP = ROOT / "app"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES: dict[str, Path] = {
    _module_name(p): p for p in sorted(APP.rglob("*.py")) if "__pycache__" not in p.parts
}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _top_level_imports(name: str, path: Path) -> set[str]:
    """The app modules ``name`` imports at module level (also inside top-level if/try blocks, but not
    under ``if TYPE_CHECKING:``, which never runs)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(stmts):
        for node in stmts:
            if isinstance(node, ast.Import):
                found.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)]
                    mod = ".".join([*base, node.module] if node.module else base)
                else:
                    mod = node.module or ""
                for a in node.names:
                    sub = f"{mod}.{a.name}"
                    found.add(sub if sub in MODULES else mod)
            elif isinstance(node, ast.If) and _is_type_checking(node.test):
                visit(node.orelse)  # imports for annotations only never run
            elif isinstance(node, (ast.If, ast.Try)):
                visit(node.body)
                visit(node.orelse)
                for h in getattr(node, "handlers", []):
                    visit(h.body)
                visit(getattr(node, "finalbody", []))

    visit(tree.body)
    ancestors = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
    return {m for m in found if m in MODULES and m != name and m not in ancestors}


def import_graph() -> dict[str, set[str]]:
    return {name: _top_level_imports(name, path) for name, path in MODULES.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph as a list of modules (first == last), or None."""
    state: dict[str, int] = {}  # 1 = on the stack, 2 = done
    stack: list[str] = []

    def dfs(u: str) -> list[str] | None:
        state[u] = 1
        stack.append(u)
        for v in sorted(graph[u]):
            if state.get(v) == 1:
                return [*stack[stack.index(v) :], v]
            if v not in state:
                found = dfs(v)
                if found:
                    return found
        stack.pop()
        state[u] = 2
        return None

    for u in sorted(graph):
        if u not in state:
            found = dfs(u)
            if found:
                return found
    return None


def test_the_cycle_finder_finds_cycles():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_imports_for_annotations_only_are_no_edges(tmp_path):
    mod = tmp_path / "m.py"
    mod.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from app.notation import sup\n")
    assert _top_level_imports("app.m", mod) == set()
    mod.write_text("try:\n    from app.notation import sup\nexcept ImportError:\n    pass\n")
    assert _top_level_imports("app.m", mod) == {"app.notation"}


def test_the_graph_sees_relative_and_absolute_imports():
    graph = import_graph()
    assert "app.lessons.exercise_types" in graph["app.lessons.exercises"]
    assert "app.lessons.generators" in graph["app.lessons.exercises"]
    assert "app.notation" in graph["app.lessons.placeholder_spec"]


def test_app_has_no_import_cycle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle in app/: " + " → ".join(cycle)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_module_of_app_imports(name):
    if name.endswith("__main__"):
        pytest.skip("runs the command line on import")
    importlib.import_module(name)
