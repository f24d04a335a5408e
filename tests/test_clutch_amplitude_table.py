"""`clutch-sweep --amplitude` in an 80-column terminal: every number whole, a sample of the rows."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from drivetrain_cli.analysis.clutch_results import shown_rows
from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]


@given(st.integers(1, 20_000), st.integers(1, 50))
def test_shown_rows_sample_evenly_from_first_to_last(n: int, most: int) -> None:
    rows, step = shown_rows(n, most)
    assert rows == sorted({*range(0, n, step), n - 1})  # every step-th row and the last
    assert len(rows) <= most + 1
    assert (step == 1) == (n <= most)  # a short sweep shows every row


def test_amplitude_table_fits_80_columns(tmp_path: Path) -> None:
    args = ["clutch-sweep", str(ROOT / "configs" / "paper_engine.yaml"), "--reduced"]
    args += ["--amplitude", "0.05deg:10deg:30", "--mean-torque", "160", "--no-plots"]
    result = CliRunner().invoke(app, [*args, "--out", str(tmp_path)], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert "…" not in result.stdout  # rich truncated nothing
    first = lines.index(next(line for line in lines if line.startswith("┡")))
    body = lines[first + 1 : lines.index(next(line for line in lines if line.startswith("└")))]
    rows, step = shown_rows(30)
    assert step == 3 and len(body) == len(rows) == 11  # rows 0, 3, ..., 27 and 29
    shares = body[-1].split("│")[2].split()  # at 10 deg every stage of Fig 9 takes a share
    assert [s.split(":")[0] for s in shares] == ["1", "2", "3", "4"]
    assert all(re.fullmatch(r"\d:[01]\.\d\d", s) for s in shares)
    assert sum(float(s.split(":")[1]) for s in shares) == pytest.approx(1.0, abs=0.02)
    assert "1 in 3 of 30 amplitudes and the last" in result.stdout
    csv_rows = (tmp_path / "clutch_amplitude.csv").read_text().splitlines()
    assert len(csv_rows) == 1 + 30  # the CSV keeps every amplitude
