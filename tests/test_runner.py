"""Every analysis a config may name in `analyses:` runs in batch through its command's code."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.cli.runner import ANALYSES
from drivetrain_cli.config.schema import AnalysisName

ROOT = Path(__file__).resolve().parents[1]


def test_registry_covers_every_analysis_the_schema_allows() -> None:
    assert set(ANALYSES) == set(AnalysisName.__args__)


def test_batch_runs_all_analyses_of_the_paper(tmp_path: Path) -> None:
    text = (ROOT / "configs" / "paper.yaml").read_text()
    names = sorted(ANALYSES)
    config = tmp_path / "all.yaml"
    config.write_text(text.replace("name: paper", "name: all") + f"\nanalyses: {names}\n")
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["batch", str(config), "--out", str(out), "--no-plots"])
    assert result.exit_code == 0, result.output
    files = sorted(p.name for p in (out / "all").iterdir())
    for expected in (
        "modes.csv",
        "frf.csv",
        "reduce.json",
        "clutch_sweep.csv",
        "campbell.csv",
        "orders.csv",
    ):
        assert expected in files
    # the sweep inside batch is the command's own: Table 6 from the same code path
    single = CliRunner().invoke(
        app,
        [
            "clutch-sweep",
            str(config),
            "--reduced",
            "--json",
            "--no-plots",
            "--out",
            str(tmp_path / "single"),
        ],
    )
    assert single.exit_code == 0, single.output
    assert (out / "all" / "clutch_sweep.csv").read_bytes() == (
        tmp_path / "single" / "clutch_sweep.csv"
    ).read_bytes()
    rows = json.loads(single.stdout)["rows"]
    assert rows[1]["stiffness"] == 1838.0  # k_c4 alone (Table 6): the clutch mode at 60.603 Hz
    assert abs(rows[1]["frequency_hz"][2] - 60.6026) < 5e-4
