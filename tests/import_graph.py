"""The import graph between drivetrain_cli's packages, read from the source (no import runs).

A package is a folder (``cli``, ``studies``, ...) or a top-level module (``api``, ``errors``).
Every import counts, at module level or inside a function (the lazy ones), except those under
``if TYPE_CHECKING:``. ``python tests/import_graph.py [ROOT]`` prints the packages, the arrows
and the circles.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "drivetrain_cli"


def _room(parts: tuple[str, ...]) -> str:
    """The package of a module given as its parts under drivetrain_cli ('cli', 'core')."""
    return parts[0] if parts else "__init__"


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> list[ast.ImportFrom | ast.Import]:
    found: list[ast.ImportFrom | ast.Import] = []

    def walk(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for other in child.orelse:
                    walk(other)
                continue
            if isinstance(child, ast.Import | ast.ImportFrom):
                found.append(child)
            walk(child)

    walk(tree)
    return found


def module_imports(root: Path = PACKAGE) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    """Each module (its parts under the package) → the package modules it imports."""
    graph: dict[tuple[str, ...], set[tuple[str, ...]]] = {}
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).with_suffix("").parts
        me = rel[:-1] if rel[-1] == "__init__" else rel
        package = rel[:-1]  # the package a relative import starts from
        targets: set[tuple[str, ...]] = set()
        for node in _imports(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith("drivetrain_cli."):
                        targets.add(tuple(alias.name.split(".")[1:]))
                continue
            if node.level == 0:
                if not (node.module or "").startswith("drivetrain_cli"):
                    continue
                base: tuple[str, ...] = tuple((node.module or "").split(".")[1:])
            else:
                up = package[: len(package) - (node.level - 1)] if node.level > 1 else package
                base = up + (tuple(node.module.split(".")) if node.module else ())
            for alias in node.names:  # `from . import api`: a module; `from .. import X`: a name
                named = (*base, alias.name)
                is_module = (root.joinpath(*named).with_suffix(".py")).exists() or (
                    root.joinpath(*named) / "__init__.py"
                ).exists()
                targets.add(named if is_module else base)
        graph[me] = targets
    return graph


def package_graph(root: Path = PACKAGE) -> dict[str, set[str]]:
    """Package → the other packages it imports."""
    rooms: dict[str, set[str]] = {}
    for me, targets in module_imports(root).items():
        mine = _room(me)
        arrows = rooms.setdefault(mine, set())
        for t in targets:
            if _room(t) != mine:
                arrows.add(_room(t))
    return rooms


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one package (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


if __name__ == "__main__":
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else PACKAGE
    g = package_graph(root)
    arrows = sorted((a, b) for a, bs in g.items() for b in bs)
    print(f"packages: {len(g)}; arrows: {len(arrows)}; circles: {circles(g)}")
    for a, b in arrows:
        print(f"  {a} -> {b}")
