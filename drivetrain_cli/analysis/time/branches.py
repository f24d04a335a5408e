"""Every steady state a time integration finds at each speed: up and down sweeps, each point
started from the previous point's end state, and several starts per speed.

A run at a speed integrates whole periods T = 2π/ω of the forcing's base frequency ω [rad/s]
(the duration and the settling time are rounded up to whole periods), so that its end state is
at forcing phase 0 and starts the next speed in phase: a sweep follows the branch it is on
until that branch ends (a fold: the jump of a hysteresis loop), as a slow test-rig sweep does.
The extra starts are the linear steady state (the time model's own start) and, seeded, that
state at a random instant of the period scaled by a random factor in [0, :data:`START_SCALE`],
which throws the run into other basins of attraction.

Each run's steady part is resampled on a uniform grid (cubic Hermite interpolation of the
integrator's θ and θ̇, exact to the step's order) and fitted by :func:`.metrics.harmonic_fit`;
the first-harmonic amplitude is that of the response harmonic k (0-peak [rad], every DOF),
as the harmonic balance reports it. Its period residual is the largest change of an elastic
angle over the last period, relative to the largest elastic peak-to-peak in that period [-]:
0 on a periodic orbit, small when settled (:data:`SETTLED`).

Two runs at one speed found the same state when their amplitude vectors differ by at most
``tolerance`` relative to the larger one, max_j |a_j − b_j| <= tol·max(‖a‖∞, ‖b‖∞): settled
runs on one orbit agree to their residual (≪ 1 %), while coexisting branches of a clearance
nonlinearity differ by tens of per cent or more (a factor of 3 in the clearance oscillator:
in contact against separating). Impact rates are reported, not compared: a non-periodic
(chaotic) rattle gives a different count in every run of one state.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ...errors import Arg, Message, ModelError
from .impact import ImpactLaw, simulate_impacts
from .integrate import Excitation, TimeHistory, linear_steady, mean_forces, simulate, static_state
from .metrics import harmonic_fit, wheel_rattle
from .model import TimeModel, rigid_modes

Sweep = Literal["none", "up", "down", "both"]
SWEEPS: tuple[str, ...] = ("none", "up", "down", "both")
START_SCALE = 4.0
"""The largest factor [-] a random start scales the linear steady state's harmonic part by."""
SETTLED = 1e-3
"""The period residual [-] below which a run counts as settled on a periodic orbit."""
SAMPLES = 64
"""Uniform samples per base period of the resampled steady part, at least (8k for a response
harmonic k above 8)."""


@dataclass(frozen=True)
class Found:
    """One run's steady state: who found it (``up``, ``down``, ``linear``, ``random 3``),
    amplitude (n,) of the response harmonic [rad, 0-peak], impacts per second on both flanks
    (b,) and contact fractions (b,) of each backlash mesh, and the period residual [-]."""

    found_by: str
    amplitude: np.ndarray
    impacts_per_s: np.ndarray
    contact_fraction: np.ndarray
    residual: float


@dataclass(frozen=True)
class Runs:
    """How to run each speed: ``duration`` and ``settle`` [s] (each rounded up to whole base
    periods), integrator ``method`` and ``rtol``, and the impact law (None: penalty)."""

    duration: float
    settle: float
    method: str
    rtol: float
    impact: ImpactLaw | None = None


def whole_periods(runs: Runs, w: float) -> tuple[float, float]:
    """The duration and settling time [s] rounded up to whole periods of ω = ``w`` [rad/s];
    at least one period of steady part."""
    T = 2.0 * math.pi / w
    settle = math.ceil(runs.settle / T - 1e-9) * T
    duration = max(math.ceil(runs.duration / T - 1e-9), round(settle / T) + 1) * T
    return duration, settle


def run_once(
    model: TimeModel,
    ex: Excitation,
    w: float,
    runs: Runs,
    start: tuple[np.ndarray, np.ndarray] | None,
) -> TimeHistory:
    """Integrate whole base periods from ``start`` (None: the linear steady state)."""
    duration, settle = whole_periods(runs, w)
    if runs.impact is not None:
        return simulate_impacts(model, ex, duration, settle, runs.impact, rtol=runs.rtol,
                                start=start)[0]  # fmt: skip
    return simulate(model, ex, duration, settle, method=runs.method, rtol=runs.rtol, start=start)


def measured(history: TimeHistory, w: float, k: int, found_by: str) -> Found:
    """The steady state of ``history`` (module docstring): amplitudes of harmonic ``k`` of
    ω = ``w`` [rad/s], impacts and contact per mesh, period residual."""
    from scipy.interpolate import CubicHermiteSpline

    T = 2.0 * math.pi / w
    t, th, om = history.t, history.theta, history.omega
    keep = np.concatenate([[True], np.diff(t) > 0.0])  # a located event repeats its time
    spline = CubicHermiteSpline(t[keep], th[:, keep], om[:, keep], axis=1)
    end = float(t[-1])
    periods = max(1, round((end - history.settle) / T))
    per = max(SAMPLES, 8 * k)  # samples per period: harmonic k well below Nyquist
    grid = end - periods * T + np.arange(periods * per) * (T / per)
    y = spline(grid)
    count = min(per // 2 - 1, max(4 * k, 16))
    coef = harmonic_fit(grid, y, w * np.arange(1, count + 1))
    amplitude = np.abs(coef[:, k - 1])
    model = history.model
    phi = rigid_modes(model)
    M = model.system.M
    P = np.eye(model.n) - phi @ np.linalg.solve(phi.T @ M @ phi, phi.T @ M) if phi.size else None
    last = y[:, -per:]
    change = th[:, -1] - spline(end - T)
    if P is not None:
        last, change = P @ last, P @ change
    spread = float(np.ptp(last, axis=1).max()) if last.size else 0.0
    residual = float(np.abs(change).max() / spread) if spread > 0.0 else 0.0
    wheels = wheel_rattle(history)
    return Found(
        found_by,
        amplitude,
        np.array([r.impacts_per_s + r.coast_impacts_per_s for r in wheels]),
        np.array([r.contact_fraction for r in wheels]),
        residual,
    )


def random_start(
    model: TimeModel, ex: Excitation, w: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """The linear steady state at a random instant of the base period, its harmonic part
    scaled by a random factor in [0, :data:`START_SCALE`], about the static state."""
    scale = rng.uniform(0.0, START_SCALE)
    instant = rng.uniform(0.0, 2.0 * math.pi / w)
    theta, omega = linear_steady(model, ex, instant)
    return static_state(model, mean_forces(model, ex)) + scale * theta, scale * omega


def sweep_runs(
    model: TimeModel,
    excitations: Sequence[Excitation],
    bases: Sequence[float],
    k: int,
    runs: Runs,
    direction: str,
) -> list[Found]:
    """One sweep over the speeds (``up``: in the given order, ``down``: reversed), each run
    started from the previous run's end state; the results in the given order."""
    order = list(range(len(excitations)))
    if direction == "down":
        order.reverse()
    out: dict[int, Found] = {}
    start = None
    for i in order:
        history = run_once(model, excitations[i], bases[i], runs, start)
        out[i] = measured(history, bases[i], k, direction)
        start = (history.theta[:, -1].copy(), history.omega[:, -1].copy())
    return [out[i] for i in range(len(excitations))]


def start_runs(
    model: TimeModel,
    ex: Excitation,
    w: float,
    k: int,
    runs: Runs,
    starts: Sequence[int],
    rng: np.random.Generator,
) -> list[Found]:
    """Runs from the starts numbered ``starts`` (0: the linear steady state; j >= 1: the
    j-th random start of the seeded generator ``rng``) at one speed."""
    found = []
    for j in starts:
        start = None if j == 0 else random_start(model, ex, w, rng)
        found.append(
            measured(
                run_once(model, ex, w, runs, start), w, k, "linear" if j == 0 else f"random {j}"
            )
        )
    return found


def distinct(found: Sequence[Found], tolerance: float) -> list[list[Found]]:
    """The runs grouped by state (module docstring: max_j |a_j − b_j| <= tolerance·max(‖a‖∞,
    ‖b‖∞) against each group's first run), groups in order of rising largest amplitude."""
    groups: list[list[Found]] = []
    for f in found:
        for g in groups:
            a, b = f.amplitude, g[0].amplitude
            if np.abs(a - b).max() <= tolerance * max(np.abs(a).max(), np.abs(b).max()):
                g.append(f)
                break
        else:
            groups.append([f])
    return sorted(groups, key=lambda g: float(np.abs(g[0].amplitude).max()))


def check_search(sweep: str, starts: int, tolerance: float) -> None:
    """``sweep`` one of :data:`SWEEPS`, ``starts`` >= 1 (or 0 with a sweep), 0 < tolerance < 1."""
    if sweep not in SWEEPS:
        raise ModelError(
            Message(Arg("sweep"), f" must be one of {', '.join(SWEEPS)}, got {sweep!r}")
        )
    least = 0 if sweep != "none" else 1
    if not (isinstance(starts, int) and least <= starts <= 1000):
        raise ModelError(
            Message(Arg("starts"), f" must be an integer from {least} to 1000, got {starts!r}")
        )
    if not (math.isfinite(tolerance) and 0.0 < tolerance < 1.0):
        raise ModelError(Message(Arg("tolerance"), f" must be in (0, 1), got {tolerance!r}"))


def every_state(
    model: TimeModel,
    excitations: Sequence[Excitation],
    bases: Sequence[float],
    k: int,
    runs: Runs,
    sweep: str,
    starts: int,
    seed: int,
    tolerance: float,
) -> list[list[list[Found]]]:
    """Per speed, its distinct steady states (each a list of the runs that found it): the
    sweeps ``sweep`` asks for, and ``starts`` fresh runs per speed (the first from the linear
    steady state, the others random, from one generator seeded with ``seed``)."""
    check_search(sweep, starts, tolerance)
    per_speed: list[list[Found]] = [[] for _ in excitations]
    for direction in {"up": ("up",), "down": ("down",), "both": ("up", "down")}.get(sweep, ()):
        for i, f in enumerate(sweep_runs(model, excitations, bases, k, runs, direction)):
            per_speed[i].append(f)
    numbers = range(starts)
    rng = np.random.default_rng(seed)
    for i, (ex, w) in enumerate(zip(excitations, bases, strict=True)):
        per_speed[i] += start_runs(model, ex, w, k, runs, list(numbers), rng)
    return [distinct(found, tolerance) for found in per_speed]
