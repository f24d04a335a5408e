"""nlfrf on a two-DOF driveline (tests/configs/rattle_pair.yaml, not the paper's): its linear
limit is the linear FRF, its stable points are the time integrator's steady states, the CLI
prints the results object, and renaming or reordering the DOFs changes nothing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.analysis.time.integrate import Excitation, simulate
from drivetrain_cli.cli import app
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.studies.simulate import time_model

PAIR = Path(__file__).resolve().parent / "configs" / "rattle_pair.yaml"


def pair(amplitude: float, rename: dict[str, str] | None = None, reverse: bool = False):
    data = yaml.safe_load(PAIR.read_text())
    data["nlfrf"]["amplitude"] = f"{amplitude} N*m"
    if rename:
        text = json.dumps(data)
        for old, new in rename.items():
            text = text.replace(f'"{old}"', f'"{new}"')
        data = json.loads(text)
    if reverse:
        data["network"]["inertias"].reverse()
    return dt.Driveline.from_dict(data, name="rattle_pair")


def test_linear_limit_is_the_linear_frf() -> None:
    """At 0.05 N·m the mesh never separates: the first harmonic of every DOF is
    |receptance|·T of ``frf`` (the same damping matrix) to 1e-9."""
    d = pair(0.05)
    r = d.nlfrf()
    b = r.branches[0]
    assert not r.marks() and bool(b.stable.all())
    hz = r.hz(b.omega)
    frf = d.frf(frequencies_hz=hz, excite="b")
    for j, dof in enumerate(r.dofs):
        expected = 0.05 * np.abs(frf.receptance[list(frf.dofs).index(dof)])
        np.testing.assert_allclose(b.amplitude[:, j], expected, rtol=1e-9)


@pytest.fixture(scope="module")
def rattling():
    d = pair(0.45)
    return d, d.nlfrf()


def test_the_mesh_separates_and_folds(rattling) -> None:
    _, r = rattling
    assert r.grazing_hz and r.folds_hz
    # the folded response has stable and unstable solutions (the up-sweep branch may end at
    # its fold stable throughout; the down-sweep branch then holds the unstable part)
    stable = np.concatenate([b.stable for b in r.branches])
    assert (~stable).any() and stable.any()


def _time_check(d, r, picks: list[int]) -> None:
    """From the HB state at t = 0 of each point, the time model's integration (RK45, rtol
    1e-9, contact switches located) keeps a first harmonic within 1 % of the HB's on every
    DOF after 60 periods."""
    b = r.branches[0]
    model, _ = time_model(d.loaded, Scenario(mean_torque=1.0))
    k = np.arange(1, r.harmonics + 1)
    for i in picks:
        w = float(b.omega[i])
        ex = Excitation("b", w * 30.0 / np.pi, 1.0, np.array([1.0]), np.array([0.45]), None)
        Q = b.coefficients[i]
        theta = Q[0] + Q[1::2].sum(axis=0)
        omega = w * (k[:, None] * Q[2::2]).sum(axis=0)
        T = 2.0 * np.pi / w
        h = simulate(model, ex, 60 * T, 50 * T, rtol=1e-9, start=(theta, omega))
        last = h.t >= h.t[-1] - 10 * T
        grid = h.t[-1] - 10 * T + np.arange(2560) * T / 256
        for j in range(model.n):
            q = np.interp(grid, h.t[last], h.theta[j, last])
            amp = 2.0 * abs(np.mean(q * np.exp(-1j * w * grid)))
            assert amp == pytest.approx(b.amplitude[i, j], rel=1e-2), (i, j)


def test_stable_points_in_contact_are_the_time_integrators_steady_states(rattling) -> None:
    d, r = rattling
    b = r.branches[0]
    first = min(e.index for e in b.events if e.kind == "contact lost")
    _time_check(d, r, [0, first // 2, first - 1])


def test_stable_separating_points_are_the_time_integrators_steady_states(rattling) -> None:
    d, r = rattling
    b = r.branches[0]
    first = min(e.index for e in b.events if e.kind == "contact lost")
    picks = [i for i in np.flatnonzero(b.stable) if i > first]
    assert picks
    _time_check(d, r, picks[:: max(1, len(picks) // 3)])


def test_renamed_and_reordered_dofs_change_nothing(rattling) -> None:
    _, r = rattling
    other = pair(0.45, rename={"a": "gear_x", "b": "gear_y"}, reverse=True).nlfrf()
    np.testing.assert_allclose(other.folds_hz, r.folds_hz, rtol=1e-8)
    np.testing.assert_allclose(other.grazing_hz, r.grazing_hz, rtol=1e-8)
    ours = r.branches[0].amplitude[:, list(r.dofs).index("b")]
    theirs = other.branches[0].amplitude[:, list(other.dofs).index("gear_y")]
    np.testing.assert_allclose(theirs, ours, rtol=1e-8)


def test_cli_json_csv_plot_and_saved_results(tmp_path: Path) -> None:
    args = ["nlfrf", str(PAIR), "--harmonics", "4", "--json", "--out", str(tmp_path)]
    done = CliRunner().invoke(app, args)
    assert done.exit_code == 0, done.output
    api = dt.load(PAIR).nlfrf(harmonics=4)
    assert json.loads(done.stdout) == json.loads(json.dumps(api.to_dict()))
    assert (tmp_path / "nlfrf.png").stat().st_size > 0
    header = (tmp_path / "nlfrf.csv").read_text().splitlines()[0].split(",")
    assert {"frequency_hz", "amplitude_a_rad", "amplitude_b_rad", "stable", "fold", "event"} <= set(
        header
    )
    saved = dt.load_results(api.save(tmp_path / "nlfrf.npz"))
    assert saved.to_dict() == api.to_dict()


def test_both_sweeps_at_once_are_refused(tmp_path: Path) -> None:
    args = [
        "nlfrf",
        str(PAIR),
        "--rpm",
        "1000:2000",
        "--frequency",
        "20:30",
        "--out",
        str(tmp_path),
    ]
    done = CliRunner().invoke(app, args)
    assert done.exit_code == 2
    assert "not both" in done.output


def test_rpm_sweep_in_contact_is_the_tangent_model_order_response() -> None:
    """tests/configs/e_axle.yaml (backlash in the power path, a free vehicle: a rigid-body
    mode) over 1000-3000 rpm: base order 24 (its only order, two-stroke grid), the meshes stay
    in contact under 150 N·m, so every DOF's order-24 amplitude is |H(24·Ω)|·4 N·m of the
    time model's tangent (K_t, C + C_contact) to 1e-9, at the speeds the results report."""
    path = PAIR.parent / "e_axle.yaml"
    d = dt.load(path)
    r = d.nlfrf(rpm=(1000.0, 3000.0), harmonics=2)
    assert r.base_order == 24.0 and r.response_harmonic == 1 and not r.marks()
    from drivetrain_cli.studies.simulate import pick_scenario

    _, chosen = pick_scenario(d.loaded, d.loaded.config.simulate, None)
    model, _ = time_model(d.loaded, chosen)
    b = r.branches[0]
    e = model.system.selector("rotor")
    C = model.C + model.C_contact
    for i in range(0, b.omega.size, 7):
        w = 24.0 * r.rpm(b.omega[i]) * 2.0 * np.pi / 60.0
        X = np.linalg.solve(model.K_tangent - w**2 * model.system.M + 1j * w * C, 4.0 * e)
        np.testing.assert_allclose(b.amplitude[i], np.abs(X), rtol=1e-9)
