"""`nlfrf --rpm` of a config with ``sources:`` (issue 22 with issue 21): every source's orders
at its own DOF with its phase. In its linear limit (no nonlinearity, or a backlash held on its
flank) the harmonic balance is the linear orders' superposition, `Driveline.orders`, to 1e-6;
orders without a common base below the limit are refused with the orders named."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.analysis.periodic import common_base
from drivetrain_cli.cli import app
from drivetrain_cli.errors import ModelError

ROOT = Path(__file__).resolve().parents[1]
EAXLE = ROOT / "configs" / "eaxle_motor_ripple.yaml"
TWO = ROOT / "tests" / "configs" / "two_sources_mesh.yaml"
TWO_PI = 2.0 * np.pi


def agrees_with_orders(d, result, order: float, picks: list[int]) -> int:
    """The HB amplitude of every DOF against |θ̈|/ω² of ``Driveline.orders`` at the HB's own
    speeds (each pair of consecutive branch points an orders grid of two), to 1e-6."""
    b = result.branches[0]
    rpm = result.rpm(b.omega)
    checked = 0
    for i in picks:
        v = d.orders(order=order, rpm=(float(rpm[i]), float(rpm[i + 1])), points=2).variants[0]
        np.testing.assert_allclose(v.rpm, rpm[i : i + 2], rtol=1e-12)
        w = order * rpm[i : i + 2] * TWO_PI / 60.0
        for j, dof in enumerate(result.dofs):
            if dof in v.magnitude:
                np.testing.assert_allclose(b.amplitude[i : i + 2, j], v.magnitude[dof] / w**2,
                                           rtol=1e-6)  # fmt: skip
                checked += 1
    return checked


def test_eaxle_motor_ripple_is_the_linear_orders() -> None:
    """The e-axle's motor ripple (orders 24 and 48 at the rotor, no nonlinear element): base
    order 24, the response at order 24 equals `orders` at order 24 on every DOF."""
    d = dt.load(EAXLE)
    result = d.nlfrf(rpm=(1000.0, 6000.0), harmonics=2)
    assert result.base_order == pytest.approx(24.0) and result.response_harmonic == 1
    b = result.branches[0]
    assert bool(b.stable.all()) and not result.marks()
    assert agrees_with_orders(d, result, 24.0, [0, b.omega.size // 2, b.omega.size - 2]) >= 18


def test_two_phased_sources_through_a_held_backlash() -> None:
    """Two sources at two DOFs, one behind a 2:1 counter-rotating mesh with a phase, both at
    order 2 of the input; the backlash held on its flank by the mean torque: no grazing, and
    the response at order 2 is the superposition `orders` gives, to 1e-6."""
    d = dt.load(TWO)
    result = d.nlfrf(rpm=(500.0, 3000.0), harmonics=4)
    assert result.base_order == pytest.approx(2.0) and result.response_harmonic == 1
    b = result.branches[0]
    assert not result.grazing_hz and bool(b.stable.all())
    picks = list(range(0, b.omega.size - 1, max(1, b.omega.size // 6)))
    assert agrees_with_orders(d, result, 2.0, picks) >= 4 * len(picks)


def test_the_phase_of_the_second_source_counts(tmp_path: Path) -> None:
    """Turning the wheel ripple's phase by 180° changes the response (the sources are
    superposed with their phases, not added in magnitude), and `orders` still agrees."""
    flipped = tmp_path / "flipped.yaml"
    flipped.write_text(TWO.read_text().replace("phase: 60 deg", "phase: 240 deg"))
    one = dt.load(TWO).nlfrf(rpm=(1000.0, 1200.0), harmonics=4)
    d = dt.load(flipped)
    two = d.nlfrf(rpm=(1000.0, 1200.0), harmonics=4)
    a, b = one.branches[0].amplitude[0], two.branches[0].amplitude[0]
    assert np.abs(a - b).max() > 0.05 * np.abs(a).max()
    agrees_with_orders(d, two, 2.0, [0])


def test_orders_without_a_common_base_are_refused(tmp_path: Path) -> None:
    """The P2 hybrid's orders 1/3 (the wheels behind a 3:1 gear), 2, 4, 24, 48 need 144
    harmonics of base 1/3: refused, exit 2, the orders named, nothing written."""
    out = tmp_path / "out"
    args = ["nlfrf", str(ROOT / "configs" / "p2_hybrid.yaml"), "--rpm", "1000:3000"]
    done = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert done.exit_code == 2, done.output
    assert "0.333333, 2, 4, 24, 48" in done.output and "k <= 60" in done.output
    assert "Traceback" not in done.output and not out.exists()


def test_common_base() -> None:
    """The largest base that divides every order: half orders of a four-stroke, a gear ratio's
    thirds; none for an irrational ratio or beyond the limit."""
    assert common_base([1.5, 2.0, 3.0]) == pytest.approx(0.5)
    assert common_base([24.0, 48.0]) == pytest.approx(24.0)
    assert common_base([2.0 / 3.0, 2.0]) == pytest.approx(2.0 / 3.0)
    with pytest.raises(ModelError, match="no common base"):
        common_base([1.0, np.sqrt(2.0)])
    with pytest.raises(ModelError, match="k <= 60"):
        common_base([1.0 / 3.0, 48.0])
