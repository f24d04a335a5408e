"""The time-domain laws (model/nonlinear.py) against their definitions."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drivetrain_cli.errors import ModelError
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.nonlinear import BacklashMeshes, Drag, StagedSprings, ramp_sign

K, C, GAP = 2.0e8, 500.0, 1.0e-4  # N/m, N*s/m, m (total clearance)


def meshes(gap: float = GAP) -> BacklashMeshes:
    return BacklashMeshes(np.array([gap]), np.array([K]), np.array([C]))


def test_dead_zone_and_contact():
    law = meshes()
    b = GAP / 2
    x = np.array([0.0, 0.9 * b, -0.9 * b, 2 * b, -3 * b])
    f = law.force(x, np.zeros_like(x))
    np.testing.assert_allclose(f, [0.0, 0.0, 0.0, K * b, -2 * K * b])


def test_contact_damper_never_pulls():
    """Leaving the flank faster than the spring relaxes: the force is 0, not negative."""
    law = meshes()
    b = GAP / 2
    x = np.array([1.01 * b, -1.01 * b])
    v = np.array([-10.0, 10.0])  # c·|v| = 5000 N > k·0.01·b = 1000 N
    np.testing.assert_array_equal(law.force(x, v), [0.0, 0.0])
    np.testing.assert_allclose(law.force(x, -v), [K * 0.01 * b + C * 10, -(K * 0.01 * b + C * 10)])


@given(st.floats(-1e-3, 1e-3), st.floats(-5.0, 5.0))
def test_zero_clearance_is_linear(x, v):
    assert meshes(0.0).force(np.array([x]), np.array([v]))[0] == pytest.approx(K * x + C * v)


@given(st.floats(-1e-3, 1e-3))
def test_backlash_energy_is_the_force_potential(x):
    """dE/dx = f for v = 0 (the strain energy ½·k·g² is the potential of the law)."""
    law, h = meshes(), 1e-9
    e = law.energy(np.array([x - h, x + h]))
    assert (e[1] - e[0]) / (2 * h) == pytest.approx(
        law.force(np.array([x]), np.zeros(1))[0], abs=1e-2
    )


def test_ramp_sign():
    np.testing.assert_array_equal(
        ramp_sign(np.array([-2.0, -0.25, 0.0, 0.5, 3.0]), 0.5), [-1, -0.5, 0, 1, 1]
    )


def test_staged_spring_hysteresis_loop_area():
    """A cycle of amplitude A in one stage encloses 4·H·A (Coulomb friction, Den Hartog 1931)."""
    curve = ClutchCurve(np.array([100.0, 600.0]), np.array([0.05]), ("1", "2"))
    H, A = 3.0, 0.02
    law = StagedSprings((curve,), np.zeros(1), (np.array([H, 10.0]),), slip_speed=1e-4)
    psi = np.linspace(0.0, 2 * np.pi, 200_001)
    x, v = A * np.sin(psi), A * np.cos(psi)
    torque = law.force(x[None, :], v[None, :])[0]
    area = np.trapezoid(torque * v, psi)  # ∮T dδ
    assert area == pytest.approx(4 * H * A, rel=1e-3)


def test_staged_spring_elastic_part_is_the_curve_and_energy_its_integral():
    curve = ClutchCurve(np.array([60.0, 180.0, 600.0]), np.array([0.02, 0.05]), ("1", "2", "3"))
    law = StagedSprings.plain((curve,))
    x = np.linspace(-0.1, 0.1, 401)[None, :]
    np.testing.assert_allclose(law.force(x, np.zeros_like(x))[0], curve.torque(x[0]))
    e = law.energy(x)[0]
    de = np.gradient(e, x[0])
    np.testing.assert_allclose(de[1:-1], curve.torque(x[0])[1:-1], atol=0.6)


def test_drag_is_constant_plus_viscous_and_regularised_near_zero():
    law = Drag(np.array([0.3]), np.array([1e-3]), slip_speed=0.5)
    assert law.torque(np.array([100.0]))[0] == pytest.approx(-0.3 - 0.1)
    assert law.torque(np.array([0.25]))[0] == pytest.approx(-0.15 - 0.25e-3)
    assert law.torque(np.array([0.0]))[0] == 0.0


def test_bad_law_values_are_refused():
    with pytest.raises(ModelError):
        BacklashMeshes(np.array([-1e-4]), np.array([K]), np.array([0.0]))
    with pytest.raises(ModelError):
        Drag(np.array([0.3]), np.array([0.0]), slip_speed=0.0)
