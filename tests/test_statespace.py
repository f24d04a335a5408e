"""State space (issue 10 item 8): eigenvalues, FRF, zero-order hold, the `export` command, and
the python-control one-liner of the README; on the paper's driveline and the RWD propshaft."""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat
from scipy.linalg import expm
from typer.testing import CliRunner

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.analysis.statespace import discretize, state_space
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import System, assemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"
RWD = ROOT / "configs" / "rwd_propshaft.yaml"
CONFIGS = [PAPER, RWD]
runner = CliRunner()


@cache
def system_of(path: Path) -> System:
    return assemble(load(path).network())


def undamped(system: System) -> System:
    """``system`` without its dampers (C = 0); rebuilt, so its damper flag follows."""
    return dataclasses.replace(system, C=np.zeros_like(system.C))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_undamped_eigenvalues_are_plus_minus_i_omega(path: Path) -> None:
    system = undamped(system_of(path))
    modal = solve_modes(system)
    ss = state_space(modal, system.dofs[0])
    lam = np.linalg.eigvals(ss.A)
    w = modal.omega[modal.n_rigid :]
    scale = w.max()
    zero = np.abs(lam) < 1e-6 * w.min()
    assert zero.sum() == 2 * modal.n_rigid  # a double 0 for each rigid-body mode
    elastic = lam[~zero]
    assert np.abs(elastic.real).max() < 1e-9 * scale  # undamped: on the imaginary axis
    expected = np.sort(np.concatenate([w, -w]))
    np.testing.assert_allclose(np.sort(elastic.imag), expected, rtol=1e-9)
    # the rigid-body modes span the Jordan chains exactly: A·[φ; 0] = 0, A·[0; φ] = [φ; 0]
    n = system.size
    for phi in modal.shapes[:, : modal.n_rigid].T:
        top, bottom = np.concatenate([phi, 0 * phi]), np.concatenate([0 * phi, phi])
        assert np.abs(ss.A @ top).max() < 1e-9 * scale * np.abs(phi).max()
        np.testing.assert_allclose(ss.A @ bottom, top, atol=1e-9 * scale * np.abs(phi).max())
    assert ss.A.shape == (2 * n, 2 * n)


def frf_case(path: Path) -> tuple[System, str, list[str]]:
    """The system, a torque input and outputs (nodes folded through a rigid mesh included)."""
    system = system_of(path)
    if path == RWD:
        return system, "m3", ["e", "os", "d", "v"]  # m3 and os move as −1.10 × cs
    return system, "f", ["f", "h", "i3", "v"]


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
@pytest.mark.parametrize(
    ("quantity", "attribute"),
    [("angle", "receptance"), ("speed", "mobility"), ("acceleration", "accelerance")],
)
def test_state_space_frf_equals_frequency_response(
    path: Path, quantity: str, attribute: str
) -> None:
    system, exc, outputs = frf_case(path)
    modal = solve_modes(system)
    damping = ModalDamping((0.05,))
    f = np.array([0.7, 7.3, 31.0, 55.5, 140.0, 465.0])
    ss = state_space(modal, exc, outputs, quantity, damping)  # type: ignore[arg-type]
    G = ss.frequency_response(f)
    reference = frequency_response(modal, f, exc, damping)
    expected = np.array([reference.response(getattr(reference, attribute), o) for o in outputs])
    np.testing.assert_allclose(G, expected, rtol=1e-8, atol=1e-12 * np.abs(expected).max())


def modal_step_response(modal, damping_ratio: float, force: np.ndarray, t: np.ndarray):
    """(θ, θ̇) (n, t) under a unit step torque from rest, mode by mode in closed form:
    θ_r = p·t²/2 for a rigid-body mode, p/ω²·[1 − e^{−ζωt}(cos ωd·t + ζ/√(1−ζ²)·sin ωd·t)] and
    θ̇_r = p·e^{−ζωt}·sin(ωd·t)/ωd for an elastic one, p = φᵀ·b (Clough & Penzien, 1993, §2-4)."""
    p = modal.shapes.T @ force
    q = np.zeros((p.size, t.size))
    dq = np.zeros_like(q)
    for r, (wr, pr) in enumerate(zip(modal.omega, p, strict=True)):
        if wr == 0.0:
            q[r], dq[r] = pr * t**2 / 2.0, pr * t
            continue
        z = damping_ratio
        wd = wr * np.sqrt(1.0 - z * z)
        decay = np.exp(-z * wr * t)
        q[r] = (
            pr / wr**2 * (1.0 - decay * (np.cos(wd * t) + z / np.sqrt(1 - z * z) * np.sin(wd * t)))
        )
        dq[r] = pr * decay * np.sin(wd * t) / wd
    return modal.shapes @ q, modal.shapes @ dq


def discrete_run(ss, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """(x (2n, steps), y (p, steps)) of the ZOH model under u[k] = 1 from x[0] = 0, by its
    recursion x[k+1] = Ad·x[k] + Bd."""
    x = np.zeros((ss.A.shape[0], steps))
    for k in range(1, steps):
        x[:, k] = ss.Ad @ x[:, k - 1] + ss.Bd[:, 0]
    return x, ss.C @ x + ss.D


def discrete_step(ss, steps: int) -> np.ndarray:
    return discrete_run(ss, steps)[1]


def test_discrete_step_equals_modal_closed_form_on_the_paper() -> None:
    system = system_of(PAPER)  # no dampers: 5 % modal damping decouples the modes
    modal = solve_modes(system)
    dt, steps = 2e-4, 1500
    ss = state_space(modal, "f", None, "speed", ModalDamping((0.05,)), dt=dt)
    t = dt * np.arange(steps)
    theta, speed = modal_step_response(modal, 0.05, system.selector("f"), t)
    y = discrete_step(ss, steps)
    np.testing.assert_allclose(y, speed, rtol=0, atol=1e-9 * np.abs(speed).max())
    angle = discretize(state_space(modal, "f", None, "angle", ModalDamping((0.05,))), dt)
    np.testing.assert_allclose(
        discrete_step(angle, steps), theta, rtol=0, atol=1e-9 * np.abs(theta).max()
    )


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_discrete_step_equals_matrix_exponential_at_the_samples(path: Path) -> None:
    """Continuous step response x(t) = ∫₀ᵗ e^{Aτ}dτ·B, the top right block of
    exp([[A, B], [0, 0]]·t) evaluated at each t_k afresh; the discrete model gets there by
    k recursions of Ad, Bd (dampers and a node input on the RWD)."""
    system, exc, outputs = frf_case(path)
    modal = solve_modes(system)
    dt, steps = 5e-4, 400
    ss = state_space(modal, exc, outputs, "acceleration", ModalDamping((0.05,)), dt=dt)
    x, y = discrete_run(ss, steps)
    n = ss.A.shape[0]
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n], augmented[:n, n:] = ss.A, ss.B
    state_scale = np.abs(x).max(axis=1)  # each state to its own size: θ and θ̇ differ
    for k in (1, 7, 50, 199, 399):
        exact = expm(augmented * (k * dt))[:n, n]
        np.testing.assert_allclose(x[:, k], exact, rtol=0, atol=1e-9 * state_scale.max())
        assert np.all(np.abs(x[:, k] - exact) <= 1e-8 * state_scale + 1e-300)
        # an acceleration row −s·M⁻¹K·θ cancels large terms: its round-off scales with |C|·|x|
        bound = 1e-9 * (np.abs(ss.C) @ np.abs(exact) + np.abs(ss.D[:, 0]))
        assert np.all(np.abs(y[:, k] - (ss.C @ exact + ss.D[:, 0])) <= bound)


def test_bad_requests_are_model_errors() -> None:
    modal = solve_modes(system_of(RWD))
    with pytest.raises(ModelError, match="dt must be"):
        state_space(modal, "e", dt=-1.0)
    with pytest.raises(ModelError, match="quantity 'jerk'"):
        state_space(modal, "e", quantity="jerk")  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="no DOF named 'zz'"):
        state_space(modal, "zz")
    with pytest.raises(ModelError, match="every mode"):
        state_space(solve_modes(system_of(RWD), 3), "e")


# --- the `export` command ---------------------------------------------------------------------


def test_export_command_writes_npz_and_mat_that_agree(tmp_path: Path) -> None:
    args = ["export", str(RWD), "--state-space", "--input", "e", "--output", "os"]
    args += ["--output", "v", "--dt", "0.001"]
    result = runner.invoke(app, [*args, "--out", str(tmp_path / "n")])
    assert result.exit_code == 0, result.output
    result = runner.invoke(app, [*args, "--format", "mat", "--out", str(tmp_path / "m")])
    assert result.exit_code == 0, result.output
    with np.load(tmp_path / "n" / "state_space.npz") as npz:
        d = dict(npz)
    m = loadmat(tmp_path / "m" / "state_space.mat")
    modal = solve_modes(system_of(RWD))
    expected = state_space(modal, "e", ["os", "v"], "speed", ModalDamping((0.05,)), dt=1e-3)
    for name in ("A", "B", "C", "D", "Ad", "Bd"):
        np.testing.assert_array_equal(d[name], getattr(expected, name))
        np.testing.assert_array_equal(m[name], getattr(expected, name))
    assert float(d["dt"]) == float(m["dt"][0, 0]) == 1e-3
    assert list(d["outputs"]) == ["speed_os", "speed_v"]
    assert [c[0] for c in m["outputs"][:, 0]] == ["speed_os", "speed_v"]
    assert list(d["states"])[:2] == ["theta_e", "theta_f"]
    assert "dampers + modal damping" in str(d["damping"])


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "nothing to export: give --state-space"),
        (["--state-space", "--format", "csv"], "--format 'csv' is not known"),
        (["--state-space", "--dt", "-1"], "--dt must be a sample time > 0 s"),
        (["--state-space", "--quantity", "jerk"], "--quantity 'jerk' is not known"),
        (["--state-space", "--input", "zz"], "no DOF named 'zz'"),
    ],
)
def test_export_command_refuses_bad_options(tmp_path: Path, extra: list[str], message: str) -> None:
    out = tmp_path / "out"
    result = runner.invoke(app, ["export", str(PAPER), *extra, "--out", str(out)])
    assert result.exit_code == 2
    assert message in result.stderr
    assert "Traceback" not in result.output
    assert not out.exists()


def test_python_control_one_liner(tmp_path: Path) -> None:
    """The README's one-liners build python-control systems with our FRF and step response."""
    readme = (ROOT / "README.md").read_text()
    assert 'control.ss(d["A"], d["B"], d["C"], d["D"])' in readme
    assert 'control.ss(d["Ad"], d["Bd"], d["C"], d["D"], float(d["dt"]))' in readme
    control = pytest.importorskip("control")
    args = ["export", str(PAPER), "--state-space", "--output", "h", "--dt", "0.0002"]
    assert runner.invoke(app, [*args, "--out", str(tmp_path)]).exit_code == 0
    with np.load(tmp_path / "state_space.npz") as npz:
        d = dict(npz)
    sys_c = control.ss(d["A"], d["B"], d["C"], d["D"])
    sys_d = control.ss(d["Ad"], d["Bd"], d["C"], d["D"], float(d["dt"]))
    modal = solve_modes(system_of(PAPER))
    f = np.array([3.0, 7.6, 40.0])
    reference = frequency_response(modal, f, "f", ModalDamping((0.05,)))
    expected = reference.response(reference.mobility, "h")
    got = np.array([complex(sys_c(2j * np.pi * fk)) for fk in f])
    np.testing.assert_allclose(got, expected, rtol=1e-8)
    assert sys_d.dt == 2e-4
    t = 2e-4 * np.arange(300)
    _, y = control.forced_response(sys_d, T=t, U=np.ones_like(t))
    _, speed = modal_step_response(modal, 0.05, system_of(PAPER).selector("f"), t)
    np.testing.assert_allclose(y, speed[system_of(PAPER).index("h")], atol=1e-9 * np.abs(y).max())
