"""The layering rules, checked in fresh interpreters through sys.modules.

model/ and analysis/ use numpy (and scipy) only; the CLI modules start without scipy or
matplotlib, which their commands import when they need them.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

LIBRARY_FORBIDDEN = ["yaml", "rich", "typer", "matplotlib", "pydantic", "click"]
CLI_FORBIDDEN = ["matplotlib", "scipy"]


def imported(statement: str, names: list[str]) -> list[str]:
    """Which of ``names`` (top-level packages) are in sys.modules after ``statement``."""
    code = (
        f"import sys, json\n{statement}\n"
        f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({names!r}))))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "statement",
    [
        "import drivetrain_cli.model",
        "import drivetrain_cli.analysis",
        "import drivetrain_cli.analysis.modal, drivetrain_cli.analysis.frf, "
        "drivetrain_cli.analysis.damping, drivetrain_cli.analysis.describe, "
        "drivetrain_cli.analysis.peaks",
    ],
)
def test_library_imports_no_io_or_ui(statement: str) -> None:
    assert imported(statement, LIBRARY_FORBIDDEN) == []


def test_library_solves_without_io_or_ui() -> None:
    """Not just importing: assembling and solving a model pulls none of them in either."""
    statement = (
        "import numpy as np\n"
        "from drivetrain_cli.model import Inertia, Network, Shaft, GearMesh, assemble\n"
        "from drivetrain_cli.analysis import solve_modes, frequency_response\n"
        "net = Network('n', (Inertia('a', 1.0), Inertia('b', 0.1), Inertia('c', 0.2)),\n"
        "    (Shaft('s', 'a', 'b', 1e3, 0.1), GearMesh('g', 'b', 'c', 0.02, 0.04, 1e8)))\n"
        "m = solve_modes(assemble(net))\n"
        "frequency_response(m, np.linspace(1, 100, 10), 'a')\n"
    )
    assert imported(statement, LIBRARY_FORBIDDEN) == []


def test_cli_starts_without_scipy_or_matplotlib() -> None:
    assert imported("import drivetrain_cli.cli", CLI_FORBIDDEN) == []


def test_package_import_is_light() -> None:
    assert imported("import drivetrain_cli", LIBRARY_FORBIDDEN + CLI_FORBIDDEN) == []


def test_a_command_imports_only_its_own_module(tmp_path: Path) -> None:
    """`drivetrain modes` builds its command alone: the other commands' modules stay unloaded."""
    paper = Path(__file__).parents[1] / "configs" / "paper.yaml"
    code = (
        "import sys, json\n"
        "from drivetrain_cli.cli import app\n"
        "from typer.testing import CliRunner\n"
        f"r = CliRunner().invoke(app, ['modes', {str(paper)!r}, '--json', '--no-plots', "
        f"'--out', {str(tmp_path)!r}])\n"
        "assert r.exit_code == 0, r.output\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('drivetrain_cli.cli.'))))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    loaded = set(json.loads(proc.stdout.strip().splitlines()[-1]))
    assert "drivetrain_cli.cli.core" in loaded
    others = {
        f"drivetrain_cli.cli.{m}" for m in ("simulate", "batch", "report", "sweep", "clutch_sweep")
    }
    assert not loaded & others, loaded & others


STUDIES_FORBIDDEN = ["typer", "rich", "click", "matplotlib"]


def test_api_studies_run_without_the_cli(tmp_path: Path) -> None:
    """Every module of drivetrain_cli.studies imports, and the Driveline's studies run (on the
    RWD config; gears and clutch stages on the paper's, which has them), without
    typer, rich, click or matplotlib: the studies are library code, the CLI only calls them."""
    configs = Path(__file__).parents[1] / "configs"
    spread = tmp_path / "rwd_spread.yaml"
    spread.write_text(
        (configs / "rwd_propshaft.yaml").read_text()
        + "tolerances:\n  - {path: network.couplings.clutch.stiffness, normal: 5 %}\n"
    )
    statement = (
        "import importlib, pkgutil\n"
        "import drivetrain_cli, drivetrain_cli.studies as studies\n"
        "for m in pkgutil.iter_modules(studies.__path__):\n"
        "    importlib.import_module(f'drivetrain_cli.studies.{m.name}')\n"
        f"rwd = drivetrain_cli.load({str(configs / 'rwd_propshaft.yaml')!r})\n"
        "rwd.campbell(); rwd.orders(points=20); rwd.sensitivity()\n"
        "rwd.sweep({'network.couplings.clutch.stiffness': (500.0, 3000.0, 4)})\n"
        "rwd.compare(rwd.variant(dmf=True)); rwd.check()\n"
        f"drivetrain_cli.load({str(spread)!r}).tolerance(samples=50)\n"
        f"paper = drivetrain_cli.load({str(configs / 'paper.yaml')!r})\n"
        "paper.gears(); paper.clutch_sweep()\n"
    )
    assert imported(statement, STUDIES_FORBIDDEN) == []


# --- the import graph between packages (read from the source: tests/import_graph.py) ----------

#: what each lower package may import from the package (besides numpy, scipy, pydantic, yaml)
MAY_IMPORT = {
    "model": {"errors", "units"},
    "config": {"model", "errors", "units"},
    "studies": {"analysis", "config", "model", "errors", "units"},
}
#: the one pair allowed to run back up: results objects import report/ lazily for their views
LAZY_PAIR = ["analysis", "report"]


def _graph() -> dict[str, set[str]]:
    from import_graph import package_graph

    return package_graph()


@pytest.mark.parametrize("package", sorted(MAY_IMPORT))
def test_lower_packages_import_nothing_above_them(package: str) -> None:
    """studies/ never imports api or cli; config/ and model/ nothing above them."""
    above = _graph()[package] - MAY_IMPORT[package]
    assert not above, f"{package}/ imports {sorted(above)}"


def test_no_import_circle_between_packages() -> None:
    """No circle, except analysis <-> report (the views' lazy imports, analysis/results.py)."""
    from import_graph import circles

    assert circles(_graph()) == [LAZY_PAIR]


def test_analysis_imports_report_only_lazily() -> None:
    """The analysis -> report arrow runs only inside functions (plot(), save(), to_uff())."""
    import ast

    from import_graph import PACKAGE

    eager = []
    for path in sorted((PACKAGE / "analysis").rglob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ImportFrom) and "report" in (node.module or "").split("."):
                eager.append(f"{path.name}:{node.lineno}")
    assert not eager, eager


def test_the_graph_sees_a_circle(tmp_path: Path) -> None:
    """The reader finds an arrow written as a lazy import, and the circle it closes."""
    from import_graph import circles, package_graph

    for name, body in {
        "a/__init__.py": "",
        "a/x.py": "def f():\n    from ..b import y\n",
        "b/__init__.py": "",
        "b/y.py": "from ..a.x import f\n",
        "c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .a import x\n",
    }.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_text(body)
    graph = package_graph(tmp_path)
    assert graph["a"] == {"b"} and graph["b"] == {"a"} and graph["c"] == set()
    assert circles(graph) == [["a", "b"]]
