"""A pure damper's torque c·Δθ̇ as a response (frf, orders, export, simulate), against the
closed form of two free discs (tests/configs/two_disc_damper.yaml)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt
from drivetrain_cli.errors import DrivetrainError

CONFIG = Path(__file__).parent / "configs" / "two_disc_damper.yaml"
J1, J2, K, C_S, C_D = 1.0, 2.0, 1.0e4, 4.0, 20.0


def _twist(w: np.ndarray) -> np.ndarray:
    """Δθ/T [rad/(N·m)] of the two discs under a unit torque at J1: (J2/(J1+J2)) /
    (k − ω²μ + iω(c_s + c_d)), μ = J1·J2/(J1+J2) (Den Hartog 1985, §2.5)."""
    mu = J1 * J2 / (J1 + J2)
    return (J2 / (J1 + J2)) / (K - w**2 * mu + 1j * w * (C_S + C_D))


def _complex(entry: dict) -> np.ndarray:
    return np.array(entry["abs"]) * np.exp(1j * np.radians(entry["deg"]))


def test_frf_damper_and_spring_damper_torques_closed_form() -> None:
    """The damper carries iω·c_d·Δθ, the damped shaft (k + iω·c_s)·Δθ, to 1e-9."""
    d = dt.load(CONFIG)
    grid = np.linspace(1.0, 40.0, 60)
    doc = d.frf(frequencies_hz=grid, response_coupling=["d", "s"]).to_dict()
    w = 2.0 * np.pi * np.array(doc["frequency_hz"])
    damper, shaft = _complex(doc["torque"]["d"]), _complex(doc["torque"]["s"])
    np.testing.assert_allclose(damper, 1j * w * C_D * _twist(w), rtol=1e-9, atol=0)
    np.testing.assert_allclose(shaft, (K + 1j * w * C_S) * _twist(w), rtol=1e-9, atol=0)
    assert doc["torque"]["d"]["unit"] == "N*m/(N*m)"


def test_orders_and_state_space_read_the_damper() -> None:
    """``orders``: |T_d| = 10 N·m·|iω c_d Δθ/T| at ω = 2·rpm·2π/60; the state space's torque
    row [0, c_d·d] gives the FRF's damper torque."""
    d = dt.load(CONFIG)
    result = d.orders(rpm=(600.0, 3000.0), points=25, response_coupling=["d"])
    v = result.variants[0]
    w = 2.0 * 2.0 * np.pi * v.rpm / 60.0
    np.testing.assert_allclose(v.torques["d"], 10.0 * np.abs(w * C_D * _twist(w)), rtol=1e-9)
    ss = d.state_space(output_coupling=["d"])
    row = ss.outputs.index("torque_d")
    f = np.array([3.0, 17.0, 29.0])
    s = 2j * np.pi * f
    A, B, C = ss.A, ss.B, ss.C
    H = np.array([C[row] @ np.linalg.solve(x * np.eye(A.shape[0]) - A, B[:, 0]) for x in s])
    np.testing.assert_allclose(H, 1j * 2 * np.pi * f * C_D * _twist(2 * np.pi * f), rtol=1e-9)


def test_simulate_damper_torque_history() -> None:
    """``simulate``: the damper's torque history is c_d·Δθ̇; with no nonlinear element it is
    the linear steady state's order-2 sinusoid, of 0-peak 10 N·m·|iω c_d Δθ/T| (half its
    peak-to-peak, to 1e-4), about a mean of 0."""
    d = dt.load(CONFIG)
    run = d.simulate(rpm=1500.0, duration=0.6, response_coupling=["d"])
    trace = run.to_dict()["coupling_torque"][0]
    assert trace["coupling"] == "d" and trace["unit"] == "N*m"
    w = 2.0 * 2.0 * np.pi * 1500.0 / 60.0
    expected = 10.0 * abs(w * C_D * _twist(np.array(w)))
    assert (trace["max"] - trace["min"]) / 2.0 == pytest.approx(expected, rel=1e-4)
    assert abs(trace["mean"]) < 2e-3 * expected


def test_an_unknown_coupling_is_refused_naming_the_damper_among_the_candidates() -> None:
    with pytest.raises(DrivetrainError, match="couplings whose torque can be asked: 's', 'd'"):
        dt.load(CONFIG).frf(response_coupling=["nope"])


def test_a_damper_to_ground_carries_c_times_its_speed(tmp_path: Path) -> None:
    """A damper between ground and J2 (d = −s_J2): T = −c·θ̇2, θ̇2 from the FRF itself."""
    text = CONFIG.read_text().replace(
        "    - {type: damper, name: d, between: [J1, J2], damping: 20 N*m*s/rad}\n",
        "    - {type: damper, name: d, between: [J1, J2], damping: 20 N*m*s/rad}\n"
        "    - {type: damper, name: bed, between: [ground, J2], damping: 3 N*m*s/rad}\n",
    )
    path = tmp_path / "grounded.yaml"
    path.write_text(text)
    frf = dt.load(path).frf(frequencies_hz=[2.0, 9.0, 31.0], response_coupling=["bed"])
    speed = frf.response(frf.mobility, "J2")
    torque = _complex(frf.to_dict()["torque"]["bed"])
    np.testing.assert_allclose(torque, -3.0 * speed, rtol=1e-9)
    assert np.all(np.abs(speed) > 0.0)
