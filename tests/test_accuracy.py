"""Natural frequencies against an extended-precision reference (mpmath, 40 digits).

The reference solves the same assembled M and K: the Cholesky factor M = L·Lᵀ and the symmetric
eigenproblem of L⁻¹·K·L⁻ᵀ (paper Eq 1), all in mpmath with ``mp.dps = 40``, so what is measured is
the float64 eigen-solution. Badly scaled variants of the paper model must stay within the error
bound that drivetrain states, and warn (PrecisionWarning) where that bound exceeds 1e-6.
"""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.analysis import PrecisionWarning, solve_modes
from drivetrain_cli.analysis.modal import PRECISION_LIMIT, eigenvalue_error_bound
from drivetrain_cli.config import load
from drivetrain_cli.model import Network, System, assemble
from drivetrain_cli.model.elements import GearMesh

mpmath = pytest.importorskip("mpmath")
PAPER = Path(__file__).parents[1] / "configs" / "paper.yaml"


def reference_hz(system: System) -> list:
    """Natural frequencies [Hz] of (M, K) in 40-digit arithmetic, ascending."""
    with mpmath.workdps(40):
        M = mpmath.matrix(system.M.tolist())
        K = mpmath.matrix(system.K.tolist())
        Linv = mpmath.inverse(mpmath.cholesky(M))
        A = Linv * K * Linv.T
        A = (A + A.T) / 2
        eigenvalues = sorted(mpmath.eigsy(A, eigvals_only=True))
        return [mpmath.sqrt(max(e, 0)) / (2 * mpmath.pi) for e in eigenvalues]


def relative_errors(system: System) -> tuple[np.ndarray, object]:
    modal = solve_modes(system)
    ref = reference_hz(system)
    f = modal.frequencies_hz
    errors = np.array(
        [float(abs((f[k] - ref[k]) / ref[k])) for k in range(modal.n_rigid, system.size)]
    )
    return errors, modal


def scaled(network: Network, vehicle: float = 1.0, mesh: float = 1.0) -> Network:
    """The network with the vehicle inertia and every flexible mesh stiffness multiplied."""
    inertias = tuple(
        dataclasses.replace(i, inertia=i.inertia * vehicle) if i.name == "v" else i
        for i in network.inertias
    )
    couplings = tuple(
        dataclasses.replace(c, stiffness=c.stiffness * mesh)
        if isinstance(c, GearMesh) and c.stiffness is not None
        else c
        for c in network.couplings
    )
    return dataclasses.replace(network, inertias=inertias, couplings=couplings)


@pytest.fixture(scope="module")
def paper() -> Network:
    return load(PAPER).network()


def test_paper_model_to_1e9(paper: Network) -> None:
    errors, modal = relative_errors(assemble(paper))
    assert modal.n_rigid == 1
    assert errors.size == 13
    assert errors.max() <= 1e-9


@pytest.mark.parametrize("gear", ["1", "2", "4", "5", "R", "N"])
def test_every_gear_to_1e9(gear: str) -> None:
    errors, _ = relative_errors(assemble(load(PAPER).network(engaged=gear)))
    assert errors.max() <= 1e-9


def test_vehicle_1e5_times_the_gear_wheels(paper: Network) -> None:
    """I_v = 48.94e3 kg·m² against gear wheels of ~5e-4 kg·m²: a ratio of 1e8."""
    network = scaled(paper, vehicle=1e3)
    wheel = min(i.inertia for i in network.inertias if i.inertia > 0.0)
    assert network.inertia("v").inertia / wheel > 1e5
    with warnings.catch_warnings():
        warnings.simplefilter("error", PrecisionWarning)
        errors, modal = relative_errors(assemble(network))
    assert errors.max() <= 1e-9
    assert modal.frequencies_hz[1] < 7.6  # a heavier vehicle lowers the surging mode


def test_mesh_1e6_times_the_clutch_warns_and_stays_within_its_bound(paper: Network) -> None:
    """k_g·R² ≈ 3.4e9 N·m/rad against k_C = 1838 N·m/rad: the low modes lose digits."""
    network = scaled(paper, mesh=1e4)
    system = assemble(network)
    mesh = next(s for s in system.springs if s.name == "mesh 3")
    torsional = mesh.stiffness * float(np.max(np.abs(mesh.deflection))) ** 2
    clutch = next(s for s in system.springs if s.name == "clutch").stiffness
    assert torsional / clutch > 1e6
    with pytest.warns(PrecisionWarning, match="badly scaled"):
        errors, modal = relative_errors(system)
    lam = modal.omega[modal.n_rigid :] ** 2
    bound = np.array([eigenvalue_error_bound(x, lam[-1]) for x in lam])
    assert bound[0] > PRECISION_LIMIT
    assert np.all(errors <= bound)  # what the warning states holds
    # the Rayleigh quotient from spring energies keeps the low frequencies to 8 digits (5.6e-10)
    assert errors[:3].max() <= 1e-8
