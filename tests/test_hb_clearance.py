"""Harmonic balance on a single-DOF clearance oscillator (Kahraman & Singh, J. Sound Vib.
142(1), 1990): J·ẍ + c·ẋ + k·g(x) = F_m + F_a·cos Ωt, g the dead zone of half gap b, with the
numbers of issue 22 (J = k = b = 1, ζ = 0.05, F_m = 0.1, F_a = 0.02). Checked against the
closed form of the contact branch, against long time integrations (scipy solve_ivp with the
contact switches as events), and against itself at more harmonics."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drivetrain_cli.analysis.hb.condensed import Condensed
from drivetrain_cli.analysis.hb.continuation import continue_branch, newton
from drivetrain_cli.analysis.hb.fourier import fourier
from drivetrain_cli.analysis.hb.response import branch
from drivetrain_cli.analysis.hb.stability import floquet_exponents, is_stable
from drivetrain_cli.analysis.hb.system import HBSystem
from drivetrain_cli.model.nonlinear import BacklashMeshes, StagedSprings

ZETA, FM, FA, B = 0.05, 0.1, 0.02, 1.0


def oscillator(H: int, fa: float = FA) -> HBSystem:
    basis = fourier(H)

    def forcing(w: float) -> np.ndarray:
        F = np.zeros((basis.m, 1))
        F[0, 0], F[1, 0] = FM, fa
        return F

    law = BacklashMeshes(np.array([2.0 * B]), np.array([1.0]), np.array([0.0]))
    return HBSystem(
        np.eye(1), 2.0 * ZETA * np.eye(1), np.zeros((1, 1)), np.zeros((1, 0)), np.eye(1), law,
        np.zeros((0, 1)), StagedSprings.plain(()), forcing, basis, ("x",), ("gap",),
    )  # fmt: skip


def linear_start(system: HBSystem, w: float) -> np.ndarray:
    """In contact: x = b + F_m/k + Re(F_a·H(Ω)·e^{iΩt}), H = 1/(1 − Ω² + 2iζΩ)."""
    Q = np.zeros((system.basis.m, 1))
    h = FA / (1.0 - w**2 + 2j * ZETA * w)
    Q[0], Q[1], Q[2] = B + FM, h.real, -h.imag
    return Q


@pytest.fixture(scope="module")
def sweep15():
    system = oscillator(15)
    return system, branch(system, linear_start(system, 0.4), 0.4, 1.4)


def solutions_at(system: HBSystem, found, w: float) -> list[np.ndarray]:
    """Every solution of the branch at Ω = w, corrected there by Newton, low amplitude first."""
    t = found.trace
    problem = Condensed.of(system)
    out = []
    for i in np.flatnonzero(np.sign(t.w[1:] - w) * np.sign(t.w[:-1] - w) <= 0.0):
        u = (w - t.w[i]) / (t.w[i + 1] - t.w[i])
        out.append(problem.recover(newton(problem, (1 - u) * t.X[i] + u * t.X[i + 1], w), w))
    return sorted(out, key=lambda Q: np.hypot(Q[1, 0], Q[2, 0]))


def amplitude(Q: np.ndarray) -> float:
    return float(np.hypot(Q[1, 0], Q[2, 0]))


def test_the_issue_numbers(sweep15) -> None:
    system, found = sweep15
    folds = np.sort(found.trace.folds)
    assert folds.size == 2
    assert folds[0] == pytest.approx(0.798, abs=0.005)  # the separating branch ends (down jump)
    assert folds[1] == pytest.approx(0.909, abs=0.005)  # the contact branch ends (up jump)
    grazing = [e.w for e in found.events if e.kind == "contact lost"]
    closed = 0.90649  # |1 − Ω² + 2iζΩ| = F_a/F_m
    assert any(abs(g - closed) < 2e-4 for g in grazing), grazing
    low, mid, high = solutions_at(system, found, 0.85)
    assert amplitude(low) == pytest.approx(0.06891, rel=0.02)
    h = FA / abs(1.0 - 0.85**2 + 2j * ZETA * 0.85)
    assert amplitude(low) == pytest.approx(h, rel=1e-9)  # in contact it is the linear FRF
    assert amplitude(high) == pytest.approx(0.2163, rel=0.02)
    assert amplitude(low) < amplitude(mid) < amplitude(high)
    verdicts = [is_stable(floquet_exponents(system, Q, 0.85), 0.85) for Q in (low, mid, high)]
    assert verdicts == [True, False, True]
    changes = sorted((e.w, e.kind) for e in found.events if e.kind.startswith("stability"))
    assert [k for _, k in changes] == ["stability regained", "stability lost"]
    np.testing.assert_allclose([w for w, _ in changes], folds, atol=2e-3)  # at the folds


def test_no_impact_single_and_double_sided_branches() -> None:
    """At F_a = 0.07 the sweep passes the no-impact branch (x > b throughout), the
    single-sided impacts (x enters the gap, never reaches −b) and the double-sided ones
    (x < −b too); at F_a = 0.02 it never reaches the back flank."""
    system = oscillator(15, 0.07)
    Q = linear_start(system, 0.4)
    Q[1:3] *= 0.07 / FA
    found = branch(system, Q, 0.4, 1.4)
    tau = np.linspace(0.0, 2.0 * np.pi, 1024, endpoint=False)
    kinds = set()
    for Q in found.Q:
        x = Q[0, 0] + sum(
            Q[2 * k - 1, 0] * np.cos(k * tau) + Q[2 * k, 0] * np.sin(k * tau)
            for k in range(1, system.basis.H + 1)
        )
        kinds.add("none" if x.min() > B else "single" if x.min() > -B else "double")
    assert kinds == {"none", "single", "double"}
    assert any(e.kind == "back flank reached" for e in found.events)


def test_converged_in_harmonics(sweep15) -> None:
    """The separating solution at Ω = 0.85 and 1.0 moves by < 0.5 % from H = 15 to 30."""
    system, found = sweep15
    fine = oscillator(30)
    for w in (0.85, 1.0):
        Q = solutions_at(system, found, w)[-1]
        Q30 = np.zeros((fine.basis.m, 1))
        Q30[: system.basis.m] = Q
        assert amplitude(newton(Condensed.of(fine), Q30, w)) == pytest.approx(
            amplitude(Q), rel=5e-3
        )


def rhs(w: float):
    def f(t: float, y: np.ndarray) -> np.ndarray:
        x, v = y
        g = x - B if x > B else x + B if x < -B else 0.0
        return np.array([v, FM + FA * np.cos(w * t) - 2.0 * ZETA * v - g])

    return f


def integrate(w: float, y0: np.ndarray, periods: int) -> tuple[np.ndarray, np.ndarray]:
    """t, x of ``periods`` forcing periods from y0 (x, ẋ), rtol 1e-10, the contact switches
    x = ±b located as events and the integration restarted there (the law has a kink)."""
    T = 2.0 * np.pi / w
    events = []
    for edge in (B, -B):
        event = lambda t, y, edge=edge: y[0] - edge  # noqa: E731
        event.terminal = True
        events.append(event)
    ts, xs, t0, y = [], [], 0.0, np.asarray(y0, dtype=float)
    end = periods * T
    while t0 < end:
        sol = solve_ivp(rhs(w), (t0, end), y, rtol=1e-10, atol=1e-12, events=events,
                        dense_output=True)  # fmt: skip
        t1 = float(sol.t[-1])
        grid = np.linspace(t0, t1, max(2, int(200 * (t1 - t0) / T)))
        ts.append(grid)
        xs.append(sol.sol(grid)[0])
        # restart just past the switch, so that the event at the start is not found again
        t0, y = t1 + 1e-9, sol.sol(t1 + 1e-9) if t1 < end else sol.y[:, -1]
    return np.concatenate(ts), np.concatenate(xs)


def period_map(w: float, y0: np.ndarray) -> np.ndarray:
    """(x, ẋ) after one forcing period from y0, the switches x = ±b located (rtol 1e-11)."""
    events = []
    for edge in (B, -B):
        event = lambda t, y, edge=edge: y[0] - edge  # noqa: E731
        event.terminal = True
        events.append(event)
    t0, y, end = 0.0, np.asarray(y0, dtype=float), 2.0 * np.pi / w
    while True:
        sol = solve_ivp(rhs(w), (t0, end), y, rtol=1e-11, atol=1e-13, events=events,
                        dense_output=True)  # fmt: skip
        if sol.t[-1] >= end:
            return sol.y[:, -1]
        t0, y = float(sol.t[-1]) + 1e-10, sol.sol(float(sol.t[-1]) + 1e-10)


def first_harmonic(t: np.ndarray, x: np.ndarray, w: float, periods: int) -> float:
    """0-peak amplitude at Ω over the last ``periods`` periods (uniform resampling)."""
    T = 2.0 * np.pi / w
    grid = t[-1] - periods * T + np.arange(periods * 256) * T / 256
    xs = np.interp(grid, t, x)
    return float(2.0 * abs(np.mean(xs * np.exp(-1j * w * grid))))


def state(Q: np.ndarray, w: float) -> np.ndarray:
    """x(0), ẋ(0) of the HB solution Q."""
    k = np.arange(1, (Q.shape[0] - 1) // 2 + 1)
    return np.array([Q[0, 0] + Q[1::2, 0].sum(), w * (k * Q[2::2, 0]).sum()])


@pytest.mark.parametrize("w", [0.6, 0.85, 1.0, 1.2])
def test_stable_branches_agree_with_time_integration(sweep15, w: float) -> None:
    """From each stable HB solution, 300 periods of time integration settle on a motion whose
    first harmonic is the HB's within 0.5 % (H = 15)."""
    system, found = sweep15
    stable = [
        Q for Q in solutions_at(system, found, w) if is_stable(floquet_exponents(system, Q, w), w)
    ]
    assert stable
    for Q in stable:
        perturbed = state(Q, w) * (1.0 + 1e-3)
        t, x = integrate(w, perturbed, 300)
        assert first_harmonic(t, x, w, 20) == pytest.approx(amplitude(Q), rel=5e-3)


def test_the_unstable_solution_is_left(sweep15) -> None:
    """Started on the unstable middle solution at Ω = 0.85 (perturbed by 10⁻⁶), the time
    integration leaves it and settles on one of the two stable ones."""
    system, found = sweep15
    low, mid, high = solutions_at(system, found, 0.85)
    t, x = integrate(0.85, state(mid, 0.85) * (1.0 + 1e-6), 300)
    settled = first_harmonic(t, x, 0.85, 20)
    assert abs(settled - amplitude(mid)) > 0.2 * amplitude(mid)
    assert min(abs(settled - amplitude(low)), abs(settled - amplitude(high))) < 5e-3 * settled


def test_continuation_both_ways_finds_the_same_folds() -> None:
    """Continued down from Ω = 1.4, the branch turns at the same folds."""
    system = Condensed.of(oscillator(15))
    Q = newton(system, linear_start(system.system, 1.4), 1.4)
    down = np.sort(continue_branch(system, Q, 1.4, 0.4).folds)
    start = newton(system, linear_start(system.system, 0.4), 0.4)
    up = np.sort(continue_branch(system, start, 0.4, 1.4).folds)
    np.testing.assert_allclose(down, up, atol=2e-3)


@pytest.mark.parametrize(("ratio", "exact"), [(2.0, 0.61102), (3.0, 0.75855), (5.0, 0.86270)])
def test_free_oscillator_backbone(ratio: float, exact: float) -> None:
    """Undamped, unloaded, unforced: a free oscillation of peak A spends two half-waves of the
    contact spring (π/ω0 each) and two flights across the gap 2b at the exit speed ω0·(A − b),
    so ω/ω0 = π/(π + 2b/(A − b)) (issue 22: 0.61102, 0.75855, 0.86270 at A/b = 2, 3, 5).
    Solved by the HB at H = 15 with x(0) = A fixing amplitude and phase (the motion is even
    in τ: cosines only), within 0.5 %."""
    basis = fourier(15)
    law = BacklashMeshes(np.array([2.0 * B]), np.array([1.0]), np.array([0.0]))
    free = HBSystem(
        np.eye(1), np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 0)), np.eye(1), law,
        np.zeros((0, 1)), StagedSprings.plain(()), lambda w: np.zeros((basis.m, 1)), basis,
        ("x",), ("gap",),
    )  # fmt: skip
    cos = np.r_[0, np.arange(1, basis.m, 2)]  # rows c0, c1, ..., cH
    A = ratio * B
    Q = np.zeros((basis.m, 1))
    Q[1] = A  # a guess: the linear oscillation of peak A
    w = 0.8
    condensed = Condensed.of(free)  # D = I: the unknowns are the coefficients of x
    for _ in range(60):
        R, J, Rw = condensed.jacobian(Q, w)
        F = np.append(R[cos], Q[cos, 0].sum() - A)  # x(0) = Σ c_k = A
        G = np.vstack(
            [np.hstack([J[np.ix_(cos, cos)], Rw[cos, None]]), np.append(np.ones(cos.size), 0.0)]
        )
        step = np.linalg.solve(G, -F)
        Q[cos, 0] += step[:-1]
        w += step[-1]
        if np.abs(step).max() < 1e-12:
            break
    assert w == pytest.approx(np.pi / (np.pi + 2.0 * B / (A - B)), rel=5e-3)
    assert w == pytest.approx(exact, rel=5e-3)


def test_in_contact_the_exponents_are_the_tangent_systems(sweep15) -> None:
    """Where the contact never opens, the Floquet exponents are the constant-coefficient
    tangent system's, −ζ·ω0 ± i·ω0·√(1 − ζ²) (ω0 = 1), exactly; on the separating solution at
    Ω = 0.85 the monodromy's multipliers are those of a numerically differentiated period of
    the time integration (the saltation of the contact damper has no jump here: c = 0)."""
    system, found = sweep15
    Q = solutions_at(system, found, 0.6)[0]
    exact = -ZETA + 1j * np.sqrt(1.0 - ZETA**2) * np.array([1.0, -1.0])
    np.testing.assert_allclose(np.sort_complex(floquet_exponents(system, Q, 0.6)),
                               np.sort_complex(exact), atol=1e-12)  # fmt: skip
    high = solutions_at(system, found, 0.85)[-1]
    T = 2.0 * np.pi / 0.85
    y0 = state(high, 0.85)
    Phi = np.empty((2, 2))
    for j in range(2):
        dy = np.zeros(2)
        dy[j] = 1e-6
        ends = [period_map(0.85, y0 + s * dy) for s in (1.0, -1.0)]
        Phi[:, j] = (ends[0] - ends[1]) / 2e-6
    mu = np.sort(np.abs(np.linalg.eigvals(Phi)))
    got = np.sort(np.abs(np.exp(floquet_exponents(system, high, 0.85) * T)))
    np.testing.assert_allclose(got, mu, rtol=2e-2)
