"""Shafts from geometry and distributed shafts: k = G·J/L, consistent and lumped element mass."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.model.elements import GROUND
from drivetrain_cli.model.shaft import distributed_shaft, polar_moment, shaft_stiffness

ROOT = Path(__file__).resolve().parents[1]
TUBE = ROOT / "configs" / "clamped_tube.yaml"
G, RHO, L, DO, DI = 80e9, 7850.0, 1.5, 0.060, 0.050
runner = CliRunner()


def exact_hz(k: int) -> float:
    """Fixed-free uniform rod: f_k = (2k − 1)·c/(4L), c = √(G/ρ) (Rao, Vibration of Continuous
    Systems, 2007, §5.3)."""
    return (2 * k - 1) * math.sqrt(G / RHO) / (4.0 * L)


def tube(n: int, mass: str) -> np.ndarray:
    """Natural frequencies [Hz] of the clamped tube in ``n`` elements."""
    J = polar_moment(DO, DI)
    nodes, shafts = distributed_shaft(
        "tube", GROUND, "tip", stiffness=G * J / L, inertia=RHO * J * L, elements=n, mass=mass
    )
    network = Network("tube", (Inertia("tip", 0.0), *nodes), shafts)
    return solve_modes(assemble(network)).frequencies_hz


def test_stiffness_from_geometry() -> None:
    """k = G·π(Do⁴ − Di⁴)/(32·L) for a hollow tube (Roark, Table 10.1 case 1)."""
    expected = 80e9 * math.pi * (0.06**4 - 0.05**4) / 32.0 / 1.5
    assert shaft_stiffness(1.5, 0.06, 0.05, 80e9) == pytest.approx(expected, rel=1e-15)
    assert polar_moment(0.02) == pytest.approx(math.pi * 0.02**4 / 32.0, rel=1e-15)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_clamped_tube_converges_consistent_from_above_lumped_from_below(mode: int) -> None:
    exact = exact_hz(mode)
    errors = {}
    for mass in ("consistent", "lumped"):
        errors[mass] = [tube(n, mass)[mode - 1] / exact - 1.0 for n in (5, 8, 50)]
    assert all(e > 0.0 for e in errors["consistent"])  # Rayleigh-Ritz: an upper bound
    assert all(e < 0.0 for e in errors["lumped"])
    for e in errors.values():
        assert abs(e[0]) > abs(e[1]) > abs(e[2])
        # second-order convergence: 10× the elements, ~100× smaller error
        assert 60.0 < e[0] / e[2] < 160.0
    assert abs(errors["consistent"][2]) < 2e-3 * mode**2


def test_total_inertia_of_a_free_tube_is_rho_j_l() -> None:
    """The rigid-body mode of a free tube between two disks carries J1 + J2 + ρ·J·L."""
    J = polar_moment(DO, DI)
    nodes, shafts = distributed_shaft(
        "tube", "a", "b", stiffness=G * J / L, inertia=RHO * J * L, elements=7
    )
    system = assemble(Network("free tube", (Inertia("a", 0.1), Inertia("b", 0.2), *nodes), shafts))
    assert not system.diagonal_mass
    ones = np.ones(system.size)
    assert ones @ system.M @ ones == pytest.approx(0.3 + RHO * J * L, rel=1e-14)
    phi = system.rigid_modes[:, 0]
    assert phi @ system.M @ phi == pytest.approx(1.0, rel=1e-14)
    assert np.ptp(phi) < 1e-15


def test_element_mass_matrices() -> None:
    """Consistent ρJL/6·[[2, 1], [1, 2]]; lumped ρJL/2 at each end (Friswell et al. 2010 §5)."""
    for mass, expected in (
        ("consistent", [[2.0, 1.0], [1.0, 2.0]]),
        ("lumped", [[3.0, 0], [0, 3.0]]),
    ):
        shaft = Shaft("s", "a", "b", 1.0, inertia=6.0, mass=mass)
        system = assemble(Network("one", (Inertia("a", 0.0), Inertia("b", 0.0)), (shaft,)))
        np.testing.assert_allclose(system.M, expected, rtol=1e-15)
        assert system.diagonal_mass == (mass == "lumped")


def test_sparse_path_agrees_with_the_dense_cholesky_path() -> None:
    """600 consistent elements (> 400 DOFs, a few modes): shift-invert Lanczos on the
    non-diagonal M gives the dense generalised solution."""
    J = polar_moment(DO, DI)
    nodes, shafts = distributed_shaft(
        "tube", GROUND, "tip", stiffness=G * J / L, inertia=RHO * J * L, elements=600
    )
    system = assemble(Network("long", (Inertia("tip", 0.0), *nodes), shafts))
    few = solve_modes(system, 5).frequencies_hz
    full = solve_modes(system).frequencies_hz[:5]
    np.testing.assert_allclose(few, full, rtol=1e-9)
    np.testing.assert_allclose(few[:3], [exact_hz(k) for k in (1, 2, 3)], rtol=1e-5)


def test_clamped_tube_config_and_its_internal_nodes(tmp_path: Path) -> None:
    loaded = load(TUBE)
    system = assemble(loaded.network())
    assert system.dofs[:2] == ("tip", "tube.1") and system.size == 8
    modal = solve_modes(system)
    assert modal.n_rigid == 0
    np.testing.assert_allclose(modal.frequencies_hz[0], tube(8, "consistent")[0], rtol=1e-13)
    result = runner.invoke(
        app, ["frf", str(TUBE), "--response", "tube.4", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    header = (tmp_path / "frf.csv").read_text().splitlines()[0]
    assert "Y_tube.4tip_abs" in header


def test_validate_shows_shaft_elements() -> None:
    result = runner.invoke(app, ["validate", str(TUBE)], env={"COLUMNS": "250"})
    text = " ".join(result.output.split())
    assert "shaft element" in text and "(consistent mass)" in text
    assert "M_ii [kg·m²] (consistent mass)" in text
    assert "0 rigid-body mode(s) (held by ground)" in text


@pytest.mark.parametrize(
    ("extra", "says"),
    [
        ("stiffness: 1000", "not both"),
        ("density: 7850", "both 'density' and 'elements'"),
        ("inner_diameter: 70 mm", "inner_diameter must be smaller"),
    ],
)
def test_bad_shaft_geometry(tmp_path: Path, extra: str, says: str) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "network:\n  inertias:\n    - {name: a, inertia: 1}\n  couplings:\n"
        "    - {type: shaft, between: [ground, a], length: 1 m, outer_diameter: 60 mm, "
        f"shear_modulus: 80 GPa, {extra}}}\n"
    )
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert "bad.yaml:5: network.couplings.0" in result.stderr + result.output
    assert says in result.stderr + result.output


def test_typo_in_a_disk_still_gets_a_suggestion(tmp_path: Path) -> None:
    """The inertias list holds disks and vehicles; a disk's unknown key is still matched."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "network:\n  inertias:\n    - {name: a, inertia: 1, inertai: 2}\n"
        "    - {name: b, inertia: 1}\n"
        "  couplings:\n    - {type: shaft, between: [a, b], stiffness: 10}\n"
    )
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert "did you mean 'inertia'?" in result.stderr + result.output
