"""Tests for three slips the suite let through (issue 18, "Tests that let wrong physics through").

* The batched solver's standard form A = L⁻¹·K·L⁻ᵀ written Lᵀ⁻¹·ΔK·L⁻¹: invisible with a
  diagonal mass matrix (L diagonal), so it is checked here against one modal solution per
  variant on models with consistent-mass shaft elements (non-diagonal M).
* A uniform tolerance ±a drawn as ±a/2: σ must be a/√3 and the draws must reach both ends.
* One random stream per parameter: the parameters become perfectly correlated. Two parameters
  drawn together must be uncorrelated, and a two-spring spread must equal the first-order
  (delta-method) one, σ_f/f = √(Σ (e_j·σ_j/p_j)²) (Papoulis, §5-4), not Σ e_j·σ_j/p_j.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.batched import linearise, loop_variants, solve_variants
from drivetrain_cli.analysis.tolerance import draw
from drivetrain_cli.cli import app
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.model.variants import with_coupling_stiffness

ROOT = Path(__file__).resolve().parents[1]


# --- the batched solver on a consistent mass matrix ----------------------------------------


def tube_network(k_clutch: float = 800.0, j_hub: float = 0.02) -> Network:
    """Flywheel - clutch - hub - distributed tube (consistent mass) - wheel - tyre - vehicle."""
    return Network(
        "tube_line",
        (
            Inertia("fw", 0.15),
            Inertia("hub", j_hub),
            Inertia("wheel", 0.6),
            Inertia("car", 40.0),
        ),
        (
            Shaft("clutch", "fw", "hub", k_clutch),
            Shaft("tube", "hub", "wheel", 9000.0, inertia=0.08, mass="consistent"),
            Shaft("tyre", "wheel", "car", 20000.0),
        ),
    )


def build(values) -> object:
    net = tube_network(j_hub=values.get("hub", 0.02))
    return assemble(with_coupling_stiffness(net, "clutch", values.get("clutch", 800.0)))


def test_the_tube_model_has_a_full_mass_matrix() -> None:
    M = assemble(tube_network()).M
    assert np.count_nonzero(M - np.diag(np.diag(M))) >= 2


def test_batched_spring_sweep_on_a_consistent_mass_matches_one_solve_per_variant() -> None:
    """A fixed M: the path that forms L⁻¹·ΔK·L⁻ᵀ once (the slip made it 1-2 % off)."""
    base = build({})
    param = linearise(build, base, "clutch", 800.0, (200.0, 5000.0))
    assert param.how == "spring"
    values = np.geomspace(200.0, 5000.0, 19)[:, None]
    batched = solve_variants(base, [param], values, track=False)
    np.testing.assert_allclose(
        batched.frequencies_hz, loop_variants(build, ["clutch"], values), rtol=1e-9, atol=1e-9
    )


def test_batched_grid_with_a_changing_mass_on_a_consistent_mass_matches_the_loop() -> None:
    """A changing M: the stacked Cholesky path, on the same non-diagonal M."""
    base = build({})
    params = [
        linearise(build, base, "clutch", 800.0, (200.0, 5000.0)),
        linearise(build, base, "hub", 0.02, (0.01, 0.05)),
    ]
    grid = np.array([[k, j] for k in (300.0, 1200.0, 4000.0) for j in (0.01, 0.03, 0.05)])
    batched = solve_variants(base, params, grid, track=False)
    reference = loop_variants(build, ["clutch", "hub"], grid)
    np.testing.assert_allclose(batched.frequencies_hz, reference, rtol=1e-9, atol=1e-9)


def test_batched_shear_modulus_sweep_of_the_clamped_tube_matches_the_loop() -> None:
    """configs/clamped_tube_5.yaml: five consistent elements, swept by the tube's G."""
    import dataclasses

    from drivetrain_cli.config import load
    from drivetrain_cli.config.paths import numeric_fields, with_values

    loaded = load(str(ROOT / "configs" / "clamped_tube_5.yaml"))
    path = "network.couplings.tube.shear_modulus"
    g0 = numeric_fields(loaded.config)[path]

    def tube(values):
        config = with_values(loaded.config, values)
        return assemble(dataclasses.replace(loaded, config=config).network())

    base = tube({})
    param = linearise(tube, base, path, g0, (0.5 * g0, 1.5 * g0))
    assert param.dK is not None and param.dM is not None and not param.dM.any()
    values = np.linspace(0.5 * g0, 1.5 * g0, 7)[:, None]
    rigid = solve_modes(base).n_rigid  # clamped: none
    batched = solve_variants(base, [param], values, track=False, build=tube, n_rigid=rigid)
    exact = np.sqrt(values / g0) * solve_modes(base).frequencies_hz[None, :]  # f ∝ √G
    np.testing.assert_allclose(batched.frequencies_hz, exact, rtol=1e-9)
    np.testing.assert_allclose(
        batched.frequencies_hz, loop_variants(tube, [path], values), rtol=1e-9
    )


# --- the draws of a tolerance study --------------------------------------------------------

N = 200_000


def test_uniform_tolerance_spans_plus_minus_a_with_sigma_a_over_root_3() -> None:
    """U(p₀ − a, p₀ + a) has σ = a/√3 and reaches both ends; the relative standard error of the
    sample σ is √(0.2/N) = 0.1 %, and P(no draw within 0.1 % of an end) = e^(-100)."""
    p0, a = 2000.0, 50.0
    x = draw([p0], ["uniform"], [a], N, seed=11)[:, 0]
    assert x.std(ddof=1) == pytest.approx(a / np.sqrt(3.0), rel=0.005)
    assert p0 - a <= x.min() < p0 - 0.999 * a
    assert p0 + 0.999 * a < x.max() <= p0 + a
    assert x.mean() == pytest.approx(p0, abs=5 * a / np.sqrt(3.0 * N))


def test_normal_tolerance_has_sigma_the_width() -> None:
    x = draw([1.0], ["normal"], [0.01], N, seed=3)[:, 0]
    assert x.std(ddof=1) == pytest.approx(0.01, rel=0.005)


def test_two_parameters_are_drawn_independently() -> None:
    """|r| of N independent pairs is about 1/√N = 0.0022; one stream per parameter makes it 1."""
    x = draw([1.0, 5.0, 3.0], ["normal", "normal", "uniform"], [0.01, 0.05, 0.2], N, seed=5)
    r = np.corrcoef(x.T)
    off = r[~np.eye(3, dtype=bool)]
    assert np.all(np.abs(off) < 0.012)


TWO_SPRINGS = """\
name: two_springs
network:
  inertias:
    - {name: a, inertia: 0.1 kg*m^2}
    - {name: b, inertia: 0.2 kg*m^2}
    - {name: c, inertia: 0.3 kg*m^2}
  couplings:
    - {type: shaft, name: s1, between: [a, b], stiffness: 2000 N*m/rad}
    - {type: shaft, name: s2, between: [b, c], stiffness: 5000 N*m/rad}
tolerances:
  - {path: network.couplings.s1.stiffness, normal: 2 %}
  - {path: network.couplings.s2.stiffness, normal: 2 %}
"""


def chain_hz(k1: float, k2: float) -> np.ndarray:
    net = Network(
        "chain",
        (Inertia("a", 0.1), Inertia("b", 0.2), Inertia("c", 0.3)),
        (Shaft("s1", "a", "b", k1), Shaft("s2", "b", "c", k2)),
    )
    return solve_modes(assemble(net)).frequencies_hz[1:]


def test_two_spring_spread_is_the_delta_method_spread(tmp_path: Path) -> None:
    """σ_f/f = √((e₁·0.02)² + (e₂·0.02)²) with e_j = (k/f)·∂f/∂k from central differences
    (e₁ + e₂ = ½: f² is homogeneous of degree 1 in the stiffnesses). Correlated draws would
    give (e₁ + e₂)·0.02 = 0.01 instead, 20-40 % more for these modes; 40,000 samples estimate σ
    to 0.35 % (1/√(2N)), and the second-order terms at 2 % are of order 1e-4 relative."""
    config = tmp_path / "two.yaml"
    config.write_text(TWO_SPRINGS)
    result = CliRunner().invoke(
        app,
        ["tolerance", str(config), "--samples", "40000", "--seed", "2", "--json",
         "--out", str(tmp_path / "o")],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    modes = json.loads(result.stdout)["modes"]
    k1, k2, h = 2000.0, 5000.0, 1e-4
    f0 = chain_hz(k1, k2)
    e1 = (chain_hz(k1 * (1 + h), k2) - chain_hz(k1 * (1 - h), k2)) / (2 * h) / f0
    e2 = (chain_hz(k1, k2 * (1 + h)) - chain_hz(k1, k2 * (1 - h))) / (2 * h) / f0
    np.testing.assert_allclose(e1 + e2, 0.5, rtol=1e-6)
    delta = f0 * 0.02 * np.sqrt(e1**2 + e2**2)
    assert np.all((e1 + e2) / np.sqrt(e1**2 + e2**2) > 1.2)  # the slip would show
    measured = np.array([m["std_hz"] for m in modes])
    np.testing.assert_allclose(measured, delta, rtol=0.02)
