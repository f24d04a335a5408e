"""Eigenvalue sensitivities (Fox & Kapoor 1968) against central finite differences."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.reduction import reduce_network
from drivetrain_cli.analysis.sensitivity import sensitivities
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import Inertia, Network, Shaft, System, assemble

PAPER = "configs/paper.yaml"
RWD = "configs/rwd_propshaft.yaml"


def systems() -> list[tuple[str, System, dict[str, float]]]:
    paper, rwd = load(PAPER).network(), load(RWD).network()
    reduced = reduce_network(paper).reduced
    return [
        ("paper full", assemble(paper), {i.name: i.inertia for i in paper.inertias}),
        ("paper reduced", reduced, dict(zip(reduced.nodes, np.diag(reduced.M), strict=True))),
        ("rwd", assemble(rwd), {i.name: i.inertia for i in rwd.inertias}),
    ]


def perturbed(system: System, j: int, step: float) -> np.ndarray:
    """λ of ``system`` with its j-th parameter (springs first, then inertias) moved by ``step``:
    a spring's stiffness (and K), or M by step·tᵀ·t, the modal solution rebuilt from scratch."""
    springs = list(system.springs)
    if j < len(springs):
        s = springs[j]
        springs[j] = dataclasses.replace(s, stiffness=s.stiffness + step)
        K = system.K + step * np.outer(s.deflection, s.deflection)
        changed = dataclasses.replace(system, K=K, springs=tuple(springs))
    else:
        changed = dataclasses.replace(system, M=system.M + step * PARAMS[j].dM)
    return solve_modes(changed).omega ** 2


PARAMS: list = []


@pytest.mark.parametrize("case", systems(), ids=lambda c: c[0])
def test_derivatives_match_central_differences(case) -> None:
    _, system, inertias = case
    modal = solve_modes(system)
    result = sensitivities(modal, inertias)
    PARAMS[:] = result.parameters
    h = 1e-5
    for j, p in enumerate(result.parameters):
        step = h * p.value
        up, down = perturbed(system, j, step), perturbed(system, j, -step)
        fd = ((up - down) / (2.0 * step))[result.modes]
        # compared as elasticities (p/2λ)·∂λ/∂p: the differences' round-off, ε·λ/step, is then
        # ε/(2h) ~ 1e-11 for every mode, while ∂λ/∂p itself spans 30 decades across modes
        lam = modal.omega[result.modes] ** 2
        e_fd = p.value * fd / (2.0 * lam)
        np.testing.assert_allclose(result.elasticity[j], e_fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("case", systems(), ids=lambda c: c[0])
def test_elasticities_sum_to_plus_and_minus_half(case) -> None:
    """f is homogeneous of degree ½ in the stiffnesses and −½ in the inertias (Euler)."""
    _, system, inertias = case
    result = sensitivities(solve_modes(system), inertias)
    kinds = np.array([p.kind for p in result.parameters])
    e = result.elasticity
    np.testing.assert_allclose(e[kinds == "stiffness"].sum(axis=0), 0.5, atol=1e-9)
    np.testing.assert_allclose(e[kinds == "inertia"].sum(axis=0), -0.5, atol=1e-9)


def test_two_disk_closed_form() -> None:
    """ω² = k·(1/J1 + 1/J2): ∂λ/∂k = λ/k, ∂λ/∂J1 = −k/J1²."""
    k, J1, J2 = 500.0, 0.2, 0.05
    system = assemble(
        Network("two", (Inertia("a", J1), Inertia("b", J2)), (Shaft("s", "a", "b", k),))
    )
    result = sensitivities(solve_modes(system), {"a": J1, "b": J2})
    lam = k * (1 / J1 + 1 / J2)
    np.testing.assert_allclose(result.dlambda[:, 0], [lam / k, -k / J1**2, -k / J2**2], rtol=1e-12)


def test_cli_clutch_mode_most_sensitive_to_clutch(tmp_path) -> None:
    result = CliRunner().invoke(
        app, ["sensitivity", PAPER, "--reduced", "--json", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.stderr
    payload = json.loads(result.stdout)
    clutch = [m for m in payload["modes"] if abs(m["frequency_hz"] - 60.60) < 0.01]
    assert len(clutch) == 1
    assert clutch[0]["most_sensitive"].startswith("clutch")
    names = [p["name"] for p in payload["parameters"]]
    e = np.abs(clutch[0]["elasticity"])
    assert names[int(e.argmax())].startswith("clutch") and e.max() > 2 * np.sort(e)[-2]


def test_cli_other_driveline_writes_table_and_chart(tmp_path) -> None:
    result = CliRunner().invoke(app, ["sensitivity", RWD, "--modes", "2", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert "most sensitive" in result.stdout
    assert (tmp_path / "sensitivity.csv").is_file() and (tmp_path / "sensitivity.png").is_file()
