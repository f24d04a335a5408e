""".mat export of modes and FRFs (scipy.io.loadmat reads back the same numbers, bit for bit),
from the library and from `modes --export mat`; the bytes repeat from run to run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.io import loadmat
from typer.testing import CliRunner

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble
from drivetrain_cli.report.matlab import frf_mat, modes_mat

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"
RWD = ROOT / "configs" / "rwd_propshaft.yaml"
runner = CliRunner()


def names(cells: np.ndarray) -> list[str]:
    return [str(c[0]) for c in cells[:, 0]]


def test_modes_command_exports_mat(tmp_path: Path) -> None:
    result = runner.invoke(
        app, ["modes", str(RWD), "--export", "mat", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    mat = loadmat(tmp_path / "modes.mat")
    modal = solve_modes(assemble(load(RWD).network()))
    np.testing.assert_array_equal(mat["frequencies_hz"][:, 0], modal.frequencies_hz)
    np.testing.assert_array_equal(mat["omega"][:, 0], modal.omega)
    np.testing.assert_array_equal(mat["shapes"], modal.shapes)
    assert names(mat["dofs"]) == list(modal.dofs)
    assert int(mat["n_rigid"][0, 0]) == modal.n_rigid == 1
    assert names(mat["descriptions"]) == list(modal.descriptions)
    assert str(mat["units"]["omega"][0, 0][0]) == "rad/s"


def test_frf_to_mat_holds_every_quantity(tmp_path: Path) -> None:
    system = assemble(load(PAPER).network())
    f = np.geomspace(0.5, 300.0, 40)
    frf = frequency_response(solve_modes(system), f, "f", ModalDamping((0.05,)))
    responses = ["f", "h", "i3", "v"]  # i3 is a node welded to i
    frf.to_mat(str(tmp_path / "frf.mat"), responses)
    mat = loadmat(tmp_path / "frf.mat")
    np.testing.assert_array_equal(mat["frequencies_hz"][:, 0], f)
    assert names(mat["dofs"]) == responses and str(mat["excitation"][0]) == "f"
    tr = frf.transmissibility()
    for key, values in [
        ("receptance", frf.receptance),
        ("mobility", frf.mobility),
        ("accelerance", frf.accelerance),
        ("transmissibility", tr),
    ]:
        expected = np.array([frf.response(values, r) for r in responses])
        np.testing.assert_array_equal(mat[key], expected)
    np.testing.assert_array_equal(mat["transmissibility"][0], np.ones(f.size))  # TR_ff = 1


def test_mat_bytes_repeat_and_carry_a_fixed_header() -> None:
    modal = solve_modes(assemble(load(PAPER).network()))
    first, second = modes_mat(modal), modes_mat(modal)
    assert first == second
    assert first.startswith(b"MATLAB 5.0 MAT-file, written by drivetrain")
    frf = frequency_response(modal, np.array([1.0, 2.0]), "f")
    assert frf_mat(frf) == frf_mat(frf)


def test_modes_refuses_an_unknown_export(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = runner.invoke(app, ["modes", str(PAPER), "--export", "uff58", "--out", str(out)])
    assert result.exit_code == 2
    assert "--export 'uff58' is not known; allowed: mat" in result.stderr
    assert not out.exists()
