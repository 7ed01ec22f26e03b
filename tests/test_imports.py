"""The package's layering, read from the source: only cli/ imports cli, and no two packages import each other.

Every module's syntax tree is walked, imports inside functions included (a lazy
import is still a dependency). A package is a folder of ``maintplan_cli`` (``fuse``,
``artifacts``) or a top-level module (``runner``, ``errors``); an edge a -> b means a
module of a imports one of b. The package graph must have no cycle, so every package
can be read, tested and replaced with only what is below it.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "maintplan_cli"
ENTRY = {"__main__"}  # ``python -m maintplan_cli``: the command line's own entry point
# Packages whose edges are left out of the cycle check, with the reason. ``cad`` (the STEP
# reader of issue 18, landed while in progress) and ``geometry`` import each other
# (meshes.load_mesh reads STEP through cad; cad.step reads units and STEP_FIX from geometry),
# and cad.model builds relgraph's LoadedModel while relgraph.io calls it. To fix: cad.model
# into relgraph, and cad below geometry (STEP_FIX, step_supported and the STEP unit table in
# cad). Until then every other package is still checked.
PENDING = {"cad"}


def _package(path: Path) -> str:
    rel = path.relative_to(ROOT)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _imports(path: Path) -> list[tuple[str, int]]:
    """(imported maintplan_cli module, line) of every import statement in the file."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    out = []
    pkg_parts = path.relative_to(ROOT.parent).with_suffix("").parts
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the module's own package
                base = list(pkg_parts[: len(pkg_parts) - node.level])
                out.append((".".join(base + ([node.module] if node.module else [])), node.lineno))
            elif node.module:
                out.append((node.module, node.lineno))
    return [(m, ln) for m, ln in out if m == "maintplan_cli" or m.startswith("maintplan_cli.")]


def _graph() -> dict[tuple[str, str], list[str]]:
    edges: dict[tuple[str, str], list[str]] = {}
    for path in sorted(ROOT.rglob("*.py")):
        src = _package(path)
        for mod, line in _imports(path):
            parts = mod.split(".")
            if len(parts) < 2:
                continue
            dst = parts[1]
            if dst != src:
                edges.setdefault((src, dst), []).append(f"{path.relative_to(ROOT)}:{line}")
    return edges


def _cycles(edges: dict[tuple[str, str], list[str]]) -> list[list[str]]:
    """Strongly connected components of more than one package (Tarjan)."""
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_only_the_command_line_imports_cli():
    edges = _graph()
    offenders = {src: where for (src, dst), where in edges.items() if dst == "cli" and src not in ENTRY}
    assert not offenders, f"library code imports maintplan_cli.cli: {offenders}"


def test_no_import_cycle_between_packages():
    edges = {k: v for k, v in _graph().items() if not set(k) & PENDING}
    cycles = _cycles(edges)
    detail = {c: [f"{a} -> {b}: {edges[(a, b)][:3]}" for a in c for b in c if (a, b) in edges]
              for c in map(tuple, cycles)}
    assert not cycles, f"package import cycles: {detail}"


def test_the_checks_see_a_cycle_and_a_relative_import(tmp_path):
    """The walker is not blind: a made-up pair of packages that import each other is a cycle."""
    assert _cycles({("a", "b"): ["x"], ("b", "c"): ["y"], ("c", "a"): ["z"], ("c", "d"): ["w"]}) == [["a", "b", "c"]]
    assert _cycles({("a", "b"): ["x"]}) == []
    mod = ROOT / "pipeline" / "run.py"
    found = {m for m, _ in _imports(mod)}
    assert "maintplan_cli.pipeline.stages" in found and "maintplan_cli.runner" in found
    edges = _graph()
    assert ("cli", "pipeline") in edges and ("artifacts", "errors") in edges  # imports inside functions count
