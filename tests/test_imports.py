"""Imports run one way: no module of ``campaign.bench`` imports one that imports it back.

The graph is read from the source with :mod:`ast`, not by importing: every ``import`` and
``from ... import`` of a ``campaign`` module counts, at module level and inside functions
(relative imports resolved). ``from pkg import name`` points at ``pkg.name`` when that is a
module, else at ``pkg``. The package ``__init__`` that Python runs before a submodule is not
counted: ``from .base import X`` depends on ``base``, not on what the package re-exports.
:func:`cycles` takes a module prefix, so that the same check can cover ``campaign`` whole.
"""

import ast
from pathlib import Path

import campaign

PACKAGE = Path(campaign.__file__).parent


def modules(root: Path, package: str) -> dict[str, Path]:
    """The modules of the package in folder ``root``, by dotted name."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def import_graph(root: Path = PACKAGE, package: str = "campaign") -> dict[str, set[str]]:
    """Module -> the modules of the package it imports (anywhere in its code)."""
    known = modules(root, package)

    def module_of(dotted: str) -> str:
        while dotted not in known and "." in dotted:  # an attribute: its module
            dotted = dotted.rsplit(".", 1)[0]
        return dotted

    def ours(dotted: str) -> bool:
        return dotted == package or dotted.startswith(package + ".")

    graph: dict[str, set[str]] = {}
    for name, path in known.items():
        here = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                targets |= {a.name for a in node.names if ours(a.name)}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = ".".join(here[: len(here) - node.level + 1] + [node.module or ""])
                    base = base.rstrip(".")
                else:
                    base = node.module or ""
                if not ours(base):
                    continue
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    targets.add(sub if sub in known else base)
        graph[name] = {module_of(t) for t in targets} - {name}
    return graph


def _components(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of ``graph`` (Tarjan), each in sorted order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _shortest_cycle(graph: dict[str, set[str]], start: str, within: set[str]) -> list[str]:
    """The shortest path ``start -> ... -> start`` inside the component ``within``."""
    paths = {start: [start]}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & within):
                if w == start:
                    return [*paths[v], start]
                if w not in paths:
                    paths[w] = [*paths[v], w]
                    nxt.append(w)
        frontier = nxt
    raise AssertionError(f"{start} is on no cycle of its component")


def cycles(prefix: str, graph: dict[str, set[str]] | None = None) -> list[list[str]]:
    """The import cycles through a module named ``prefix`` or ``prefix.*``.

    One per group of modules that import each other (directly or through others), as the
    shortest cycle from its first module under ``prefix``, e.g.
    ``['campaign.bench.recording', 'campaign.bench.csv', 'campaign.bench.recording']``.
    """
    graph = import_graph() if graph is None else graph
    out = []
    for comp in _components(graph):
        mine = [m for m in comp if m == prefix or m.startswith(prefix + ".")]
        if len(comp) > 1 and mine:
            out.append(_shortest_cycle(graph, mine[0], set(comp)))
    return out


def _shown(found: list[list[str]]) -> str:
    return "; ".join(" -> ".join(c) for c in found)


def test_no_module_of_campaign_imports_a_module_that_imports_it_back():
    found = cycles("campaign", import_graph())
    assert not found, _shown(found)


def test_the_plan_loads_without_numba_or_scipy():
    import subprocess
    import sys

    code = ("import sys, campaign.plan; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'numba', 'scipy', 'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_bench_modules_import_one_way():
    graph = import_graph()
    assert "campaign.bench.recording" in graph and "campaign.errors" in graph
    found = cycles("campaign.bench", graph)
    assert not found, f"import cycles through campaign.bench: {_shown(found)}"


def test_a_cycle_through_a_function_level_relative_import_is_found(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "errors.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("from .a import f\n")
    (pkg / "sub" / "a.py").write_text("from ..errors import E\n\ndef f():\n    from . import b\n")
    (pkg / "sub" / "b.py").write_text("import pkg.sub.c as c\n")
    (pkg / "sub" / "c.py").write_text("from pkg.sub.a import f\n")
    graph = import_graph(pkg, "pkg")
    assert graph["pkg.sub.a"] == {"pkg.errors", "pkg.sub.b"}
    assert graph["pkg.sub"] == {"pkg.sub.a"}
    assert cycles("pkg.sub", graph) == [["pkg.sub.a", "pkg.sub.b", "pkg.sub.c", "pkg.sub.a"]]
    assert cycles("pkg.errors", graph) == []
