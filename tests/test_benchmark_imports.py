"""Every name a benchmark imports from the package exists: benchmarks are scripts no test runs,
so a moved name broke one silently (bench_studies imported ``solver`` from cli.common)."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

BENCHMARKS = sorted((Path(__file__).resolve().parents[1] / "benchmarks").glob("*.py"))


def package_imports(path: Path) -> list[tuple[str, str]]:
    """(module, name) of every ``from drivetrain_cli… import name`` in ``path``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("drivetrain_cli"):
            found += [(node.module, alias.name) for alias in node.names]
    return found


@pytest.mark.parametrize("path", BENCHMARKS, ids=lambda p: p.name)
def test_a_benchmarks_package_imports_resolve(path: Path) -> None:
    for module, name in package_imports(path):
        mod = importlib.import_module(module)
        if not hasattr(mod, name):
            importlib.import_module(f"{module}.{name}")  # a submodule
