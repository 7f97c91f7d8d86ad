"""The package's import structure: no import cycle, and the suite (``lcverify``, with its
catalogue ``lcverify.manufactured``) never imports a solver module (``reference_solver``); an
implementation is named as ``package.module:callable`` and loaded at run time."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("lcverify", "reference_solver")
SUITE = ("lcverify",)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}


def _resolve(name: str, known) -> str | None:
    """The known module an imported name belongs to (``a.b.c`` may be module a.b's attribute c)."""
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module: str, path: Path, known, top_level_only: bool) -> set[str]:
    tree = ast.parse(path.read_text())
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    out = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for n in names:
            target = _resolve(n, known)
            # a package's own __init__ runs before its modules: not an edge of a cycle
            if target and target != module and not module.startswith(target + "."):
                out.add(target)
    return out


def _graph(top_level_only: bool) -> dict[str, set[str]]:
    known = _modules()
    return {m: _imports(m, p, known, top_level_only) for m, p in known.items()}


def _cycle(graph) -> list[str] | None:
    """One cycle of ``graph`` (a list of modules, first == last), or None."""
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == "open":
                return stack[stack.index(n) :] + [n]
            if n not in state:
                found = visit(n)
                if found:
                    return found
        stack.pop()
        state[m] = "done"
        return None

    for m in sorted(graph):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


@pytest.mark.parametrize("top_level_only", [True, False], ids=["module-level", "with-deferred"])
def test_no_import_cycle(top_level_only):
    """Not even through an import deferred into a function (which only hides a cycle)."""
    cycle = _cycle(_graph(top_level_only))
    assert cycle is None, " -> ".join(cycle)


def test_the_suite_imports_no_solver_module():
    graph = _graph(top_level_only=False)
    bad = sorted(
        f"{m} imports {n}"
        for m, targets in graph.items()
        if m.startswith(SUITE)
        for n in targets
        if n.startswith("reference_solver")
    )
    assert not bad, bad


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
