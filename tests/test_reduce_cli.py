"""`drivetrain reduce`, and `--reduced` on `modes` and `frf`, end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app

PAPER = "configs/paper.yaml"
runner = CliRunner()


def run_json(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_reduce_side_by_side(tmp_path) -> None:
    data = run_json("reduce", PAPER, "--out", str(tmp_path))
    assert data["kept"] == ["f", "h", "i", "o5", "o", "v"]
    assert data["method"] == "lumped" and data["band_hz"] == [0.5, 500.0]
    modes = data["modes"]
    assert [m["full_index"] for m in modes[:4]] == [0, 1, 2, 3]
    np.testing.assert_allclose(
        [m["reduced_hz"] for m in modes[1:4]], [7.6093, 60.6026, 272.806], rtol=1e-5
    )
    np.testing.assert_allclose(
        [m["full_hz"] for m in modes[1:4]], [7.6000, 60.7469, 272.465], rtol=1e-5
    )
    assert all(m["mac"] > 0.999 for m in modes[:4])  # MAC ≈ 1 for the first three elastic modes
    mac = np.array(data["mac"])
    assert mac.shape == (6, 14)
    assert all(abs(m["relative_error"]) < 3e-3 for m in modes[1:4])
    db = data["max_db_difference"]
    assert set(db) == set(data["kept"]) and max(db[d] for d in ("f", "h", "i")) < 1.0
    for name in ("reduce.csv", "mac.csv", "reduce.png", "reduce_shapes.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert (tmp_path / "mac.csv").read_text().count("\n") == 7


def test_reduce_guyan_and_explicit_keep(tmp_path) -> None:
    data = run_json(
        "reduce",
        PAPER,
        "--method",
        "guyan",
        "--keep",
        "f",
        "--keep",
        "h",
        "--keep",
        "i",
        "--keep",
        "o",
        "--keep",
        "v",
        "--no-plots",
        "--out",
        str(tmp_path),
    )
    assert data["kept"] == ["f", "h", "i", "o", "v"]
    np.testing.assert_allclose(
        [m["reduced_hz"] for m in data["modes"][1:3]], [7.6, 60.7], rtol=5e-3
    )


@pytest.mark.parametrize("args", [["--method", "modal"], ["--keep", "nope"], ["--keep", "f"]])
def test_reduce_bad_input_exits_2(tmp_path, args) -> None:
    result = runner.invoke(app, ["reduce", PAPER, "--no-plots", "--out", str(tmp_path), *args])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert not list(tmp_path.iterdir())


def test_modes_reduced_is_the_paper_6dof_model(tmp_path) -> None:
    data = run_json("modes", PAPER, "--reduced", "--no-plots", "--out", str(tmp_path))
    assert data["dofs"] == ["f", "h", "i", "o5", "o", "v"]
    f = [m["frequency_hz"] for m in data["modes"]]
    assert [round(x, 2) for x in f[1:3]] == [7.61, 60.60] and round(f[3], 1) == 272.8


def test_modes_reduced_dmf_has_seven_dofs(tmp_path) -> None:
    data = run_json("modes", PAPER, "--reduced", "--dmf", "--no-plots", "--out", str(tmp_path))
    assert len(data["dofs"]) == 7
    f = [m["frequency_hz"] for m in data["modes"]]
    assert [round(x, 2) for x in f[1:4]] == [7.11, 22.84, 123.96]


@pytest.mark.parametrize("gear", ["1", "2", "3", "4", "5", "R"])
def test_every_gear_reduces(tmp_path, gear) -> None:
    modes = run_json(
        "modes", PAPER, "--reduced", "--engaged", gear, "--no-plots", "--out", str(tmp_path)
    )
    red = run_json("reduce", PAPER, "--engaged", gear, "--no-plots", "--out", str(tmp_path))
    assert modes["dofs"] == red["kept"]
    assert modes["modes"][0]["frequency_hz"] == 0.0
    for m in red["modes"][1:4]:
        assert m["mac"] > 0.99 and abs(m["relative_error"]) < 5e-3
    assert max(red["max_db_difference"].values()) < 3.0


def test_frf_reduced(tmp_path) -> None:
    data = run_json(
        "frf", PAPER, "--reduced", "--no-plots", "--points", "50", "--out", str(tmp_path)
    )
    assert set(data["mobility"]) == {"f", "h", "i"} and len(data["frequency_hz"]) == 50
