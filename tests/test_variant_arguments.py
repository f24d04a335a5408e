"""Studies take a :class:`~drivetrain_cli.studies.variant.Variant`, not loose ``(engaged, dmf,
reduced)`` flags: an AST scan of every function below cli/ that takes two or three of them."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "drivetrain_cli"
FLAGS = {"engaged", "dmf", "reduced"}
#: the functions that may, each with its reason
ALLOWED = {
    # the facade's own way to make a variant: its arguments are what a Variant holds
    "api.py": {"variant"},
    # the config layer builds a variant's network; it sits below studies/variant.py
    "config/__init__.py": {"network"},
    # analysis/ imports numpy and scipy only: it cannot take the studies' Variant
    "analysis/model_compare.py": {"compare_dmf"},
}


def loose_flag_functions() -> list[str]:
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        where = path.relative_to(PACKAGE).as_posix()
        if where.startswith("cli/"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                a = node.args
                names = {x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)}
                if len(names & FLAGS) >= 2 and node.name not in ALLOWED.get(where, set()):
                    found.append(f"{where}:{node.lineno} {node.name}")
    return found


def test_no_study_takes_loose_variant_flags() -> None:
    assert loose_flag_functions() == []
