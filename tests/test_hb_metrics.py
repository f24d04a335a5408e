"""Rattle metrics from the harmonic balance (issue 23, :mod:`drivetrain_cli.analysis.hb.metrics`):
on the clearance oscillator's separating branch against an independent time integration of the
same oscillator written out here, in contact against Parseval's closed form, and on a stable
separating branch of a two-gear pair (not the paper's) against ``simulate``'s severity."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import wheel_rattle
from drivetrain_cli.analysis.time.severity import severity
from drivetrain_cli.cli import app
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.studies.simulate import time_model

ROOT = Path(__file__).resolve().parents[1]
OSCILLATOR = ROOT / "configs" / "clearance_oscillator.yaml"
PAIR = ROOT / "tests" / "configs" / "rattle_pair.yaml"


@pytest.fixture(scope="module")
def oscillator():
    return dt.load(OSCILLATOR).nlfrf()


def start_state(Q: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """q(0) [rad] and q̇(0) [rad/s] of Fourier coefficients Q (2H + 1, n) at ω [rad/s]."""
    k = np.arange(1, (Q.shape[0] - 1) // 2 + 1)
    return Q[0] + Q[1::2].sum(axis=0), w * (k[:, None] * Q[2::2]).sum(axis=0)


def test_the_separating_branch_of_the_clearance_oscillator_matches_a_time_integration(
    oscillator,
):
    """At the stable separated point nearest Ω = 0.85 rad/s: ẍ + 0.1·ẋ + g(x) = 0.1 +
    0.02·cos Ωt, g the dead zone of half gap 1 (J = k = b = 1, the config's numbers), integrated
    by solve_ivp for 200 periods from the harmonic balance's state, its gap crossings located as
    events. One impact per period; its speed, the free fraction, the energy rate ½·v²/T and the
    force spread agree within 1e-4 (H = 15; a wrong factor in any of them is far outside)."""
    r, (b,) = oscillator.rattle[0], oscillator.branches
    on = np.flatnonzero(r.contact_lost[:, 0] & b.stable)
    i = on[np.argmin(np.abs(b.omega[on] - 0.85))]
    w = float(b.omega[i])
    assert abs(w - 0.85) < 0.005
    T = 2.0 * np.pi / w

    def gap(x):
        return np.where(x > 1.0, x - 1.0, np.where(x < -1.0, x + 1.0, 0.0))

    def rhs(t, y):
        return [y[1], 0.1 + 0.02 * np.cos(w * t) - 0.1 * y[1] - gap(y[0])]

    x0, v0 = start_state(b.coefficients[i], w)
    events = [lambda t, y: y[0] - 1.0, lambda t, y: y[0] + 1.0]
    sol = solve_ivp(rhs, (0.0, 200.0 * T), [x0[0], v0[0]], rtol=1e-11, atol=1e-12,
                    events=events, dense_output=True, max_step=T / 50.0)  # fmt: skip
    t0 = 199.0 * T
    upper = sol.t_events[0][sol.t_events[0] >= t0]
    assert upper.size == 2 and sol.t_events[1][sol.t_events[1] >= t0].size == 0
    v = sol.sol(upper)[1]
    entry, exit_ = upper[v > 0.0][0], upper[v < 0.0][0]  # into the upper flank, out of it
    speed = float(v[v > 0.0][0])
    contact = (exit_ - entry) % T
    samples = sol.sol(np.linspace(t0, t0 + T, 200_001)[:-1])[0]
    assert r.impacts_per_period[i, 0] == 1.0 and r.bounces_per_period[i, 0] == 0.0
    assert r.impact_speed_m_s[i, 0] == pytest.approx(speed, rel=1e-4)
    assert r.free_fraction[i, 0] == pytest.approx(1.0 - contact / T, rel=1e-4)
    assert r.energy_rate_w[i, 0] == pytest.approx(0.5 * speed**2 / T, rel=2e-4)
    assert r.impacts_per_s[i, 0] == pytest.approx(1.0 / T, rel=1e-12)
    assert r.mesh_force_std_n[i, 0] == pytest.approx(gap(samples).std(), rel=1e-4)


def test_in_contact_no_impact_and_the_force_spread_is_parsevals(oscillator):
    """Where the oscillator keeps contact (x > b throughout) nothing is lost or hit, and the
    force k·(x − b) has the spread √(Σ_k (c_k² + s_k²)/2) of its harmonics (Parseval)."""
    r, (b,) = oscillator.rattle[0], oscillator.branches
    kept = np.flatnonzero(~r.contact_lost[:, 0])
    assert kept.size > 10
    Q = b.coefficients[kept, :, 0]
    assert np.all(r.free_fraction[kept, 0] == 0.0) and np.all(r.impacts_per_period[kept] == 0)
    assert np.all(r.energy_rate_w[kept, 0] == 0.0)
    parseval = np.sqrt(0.5 * (Q[:, 1:] ** 2).sum(axis=1))
    np.testing.assert_allclose(r.mesh_force_std_n[kept, 0], parseval, rtol=1e-9)


@pytest.mark.skipif(not kernel.available(), reason="needs numba (scipy: minutes)")
def test_a_stable_separating_branch_of_the_gear_pair_matches_simulate():
    """rattle_pair (two gears on a quill shaft, 5e6 N/m through 0.1 mm): at the stable
    separated point of largest impact energy rate, 80 periods of the time model from the
    harmonic balance's state, the last 20 measured by ``simulate``'s severity and wheel
    metrics: the same impacts per period (3), the energy and impulse rates and the free
    fraction within 1 %, the mesh-force spread within 0.5 % and the fastest impact within 2 %
    (measured: 0.3 %, 0.1 %, 0.7 %, 0.1 %, 1.3 %; the harmonic balance's truncation at H = 24
    and the run's slight modulation, its energy rate's batch SE 0.4 %)."""
    d = dt.load(PAIR)
    result = d.nlfrf()
    best = max(
        ((k, int(i)) for k, (b, r) in enumerate(zip(result.branches, result.rattle, strict=True))
         for i in np.flatnonzero(r.contact_lost[:, 0] & b.stable)),
        key=lambda ki: result.rattle[ki[0]].energy_rate_w[ki[1], 0],
    )  # fmt: skip
    b, r = result.branches[best[0]], result.rattle[best[0]]
    i = best[1]
    w = float(b.omega[i])
    model, _ = time_model(d.loaded, Scenario(mean_torque=1.0))
    ex = Excitation("b", w * 30.0 / np.pi, 1.0, np.array([1.0]), np.array([0.45]))
    T = 2.0 * np.pi / w
    h = simulate(model, ex, 80 * T, 60 * T, method=COMPILED, rtol=1e-9,
                 start=start_state(b.coefficients[i], w))  # fmt: skip
    threshold = result.meshes[0].threshold
    (s,) = severity(h, 1.0, threshold, None)
    (wr,) = wheel_rattle(h)
    assert s.impacts_per_s_se <= 1e-12 * s.impacts_per_s  # periodic: one count per batch
    assert s.energy_rate_w_se < 0.01 * s.energy_rate_w
    assert r.impacts_per_period[i, 0] == 3.0
    assert s.impacts_per_cycle == pytest.approx(3.0, rel=1e-3)
    assert r.impact_speed_m_s[i, 0] == pytest.approx(wr.impact_velocity_max, rel=2e-2)
    assert r.energy_rate_w[i, 0] == pytest.approx(s.energy_rate_w, rel=1e-2)
    assert r.impulse_rate_n[i, 0] == pytest.approx(s.impulse_rate_n, rel=1e-2)
    assert r.free_fraction[i, 0] == pytest.approx(wr.free_fraction, rel=1e-2)
    assert r.mesh_force_std_n[i, 0] == pytest.approx(wr.mesh_force_std, rel=5e-3)
    assert result.meshes[0].restitution == pytest.approx(s.restitution, rel=1e-12)


def test_nlfrf_prints_and_writes_the_rattle_metrics(tmp_path):
    """``nlfrf`` shows the rattle table and its JSON holds each branch's metrics per mesh."""
    runner = CliRunner()
    args = ["nlfrf", str(OSCILLATOR), "--harmonics", "5", "--no-plots", "--out", str(tmp_path)]
    shown = runner.invoke(app, args, env={"COLUMNS": "200"})
    assert shown.exit_code == 0 and "rattle on the branches" in shown.stdout
    data = json.loads(runner.invoke(app, [*args, "--json"]).stdout)
    rattle = data["branches"][0]["rattle"]["gap"]
    assert len(rattle["energy_rate_w"]) == len(data["branches"][0]["omega_rad_s"])
    assert any(rattle["contact_lost"]) and data["impact_threshold_m_s"] == {"gap": 0.01}


def test_the_metrics_do_not_depend_on_names_or_units(tmp_path):
    """The oscillator with its DOF and mesh renamed and its lengths in mm: the same metrics,
    under the new mesh name (they come from the rows and laws, not from names or units)."""
    text = OSCILLATOR.read_text()
    for old, new in (("x, ground", "osc, ground"), ("name: x,", "name: osc,"),
                     ("engine: x", "engine: osc"), ("name: gap", "name: lash"),
                     ("radii: [1 m, 1 m]", "radii: [1000 mm, 1000 mm]"),
                     ("stiffness: 1 N/m", "stiffness: 0.001 N/mm"),
                     ("backlash: 2 m", "backlash: 2000 mm")):  # fmt: skip
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "renamed.yaml"
    path.write_text(text)
    a, b = dt.load(OSCILLATOR).nlfrf(harmonics=5), dt.load(path).nlfrf(harmonics=5)
    assert [m.name for m in b.meshes] == ["lash"]
    for name, values in a.rattle[0].__dict__.items():
        np.testing.assert_allclose(b.rattle[0].__dict__[name], values, rtol=1e-12, err_msg=name)
    assert (
        a.to_dict()["branches"][0]["rattle"]["gap"] == b.to_dict()["branches"][0]["rattle"]["lash"]
    )
