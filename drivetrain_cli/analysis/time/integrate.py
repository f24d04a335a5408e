"""Excitation, operating point, linear steady start and the integration of a :class:`TimeModel`.

The engine torque at the engine DOF is T(t) = T_m + s(t)·ΔT + Σ_n A_n(Ω(t))·cos(n·φ(t)) [N·m],
orders n [per rev], every harmonic in cosine phase at t = 0 (the config gives no phases). The
crank speed Ω(t) = Ω₀ + α·t [rad/s] is constant (α = 0) or ramped (a run-up or run-down), and
the phase of order n is n times the crank angle φ(t) = ∫Ω dt = Ω₀·t + ½·α·t² [rad] (the
instantaneous frequency of a chirp is the derivative of its phase: Brandt, Noise and Vibration
Analysis, 2011, §12.2); the amplitudes A_n [N·m, 0-peak] follow the engine's torque table at the
instantaneous speed. s(t) is a tip-in/tip-out: 0 before ``t_on``, a linear rise to 1 over
``rise`` s, held, then a linear fall to 0 over ``fall`` s from ``t_off`` (:class:`TorqueStep`).
A road load at the vehicle DOF balances the mean power of the engine torque, the drag and the
step (the mean rotation follows Ω(t) and takes no power of its own; under a ramp its d'Alembert
force −M·r·α is left out, being mass-orthogonal to every elastic mode: it would only move the
rigid-body mode, which no mesh deflection sees). The run starts from the linear steady state
θ = θ_s + Re Σ_n A_n·H_n·e^{inΩt}, H_n = (K_t − ω_n²M + iω_nC)⁻¹·e the receptance of the
tangent model (backlash meshes in contact, paper Eqs 29-30), so transients are short, and
the first ``settle`` seconds are discarded by the metrics.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...errors import ModelError
from .events import ContactEvents, initial_modes, integrate_pieces, penalty_event
from .model import TimeModel, rigid_modes

COMPILED = "DP54-numba"  # the optional compiled integrator (analysis/time/kernel.py)


@dataclass(frozen=True)
class TorqueStep:
    """A tip-in (``delta`` > 0) or tip-out (< 0) of the engine's mean torque, and its return.

    delta [N·m] is added over a linear ramp from ``t_on`` [s] lasting ``rise`` [s]; from
    ``t_off`` [s] (inf: never) it is taken back over ``fall`` [s].
    """

    delta: float
    t_on: float
    rise: float
    t_off: float = np.inf
    fall: float = 0.0

    def factor(self, t: np.ndarray | float) -> np.ndarray:
        """s(t) in [0, 1] [-]."""
        return step_factor(np.asarray(t, dtype=float), self.times())

    def times(self) -> np.ndarray:
        """(4,) t_on, rise, t_off, fall [s] as the compiled kernel takes them."""
        return np.array([self.t_on, self.rise, self.t_off, self.fall], dtype=float)


def step_factor(t: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The tip-in/tip-out ramp s(t) of ``times`` = (t_on, rise, t_off, fall) [s]."""
    t_on, rise, t_off, fall = times
    up = np.clip((t - t_on) / rise, 0.0, 1.0) if rise > 0.0 else (t >= t_on) * 1.0
    down = np.clip((t - t_off) / fall, 0.0, 1.0) if fall > 0.0 else (t >= t_off) * 1.0
    return up * (1.0 - down)


@dataclass(frozen=True)
class Excitation:
    """Engine torque at DOF ``at``: mean ``mean_torque`` [N·m] and harmonics at ``rpm``.

    orders : (h,) [per rev]; amplitudes : (h,) 0-peak [N·m] at this speed. ``load_at`` is the
    DOF that takes the road load (the vehicle role); None if no mean power needs balancing.
    ramp : dΩ/dt as rpm per second (0: steady; a run-up > 0, a run-down < 0), ``rpm`` the start.
    table_rpm (g,) [rpm], table (h, g) [N·m 0-peak] : the amplitudes against speed that a ramp
    follows (None: ``amplitudes`` throughout). step : a tip-in/tip-out of the mean torque.
    sites, phases : each harmonic's DOF and phase [rad] (None: every harmonic at ``at``, in
    cosine phase). means : further constant torques (DOF, T [N·m]) beside ``mean_torque`` at
    ``at``, each at its own DOF (the mean torques of the sources), in the mean force and its
    road load (:func:`mean_forces`).
    """

    at: str
    rpm: float
    mean_torque: float
    orders: np.ndarray
    amplitudes: np.ndarray
    load_at: str | None = None
    ramp: float = 0.0
    table_rpm: np.ndarray | None = None
    table: np.ndarray | None = None
    step: TorqueStep | None = None
    sites: tuple[str, ...] | None = None
    phases: np.ndarray | None = None
    means: tuple[tuple[str, float], ...] = ()

    def force_rows(self, system: Any) -> tuple[np.ndarray, np.ndarray]:
        """(g, n) the unit generalised force of each DOF a harmonic acts at, and (h,) the row
        of each harmonic (as floats): ``sites`` names each harmonic's DOF; None puts every
        harmonic at ``at`` (one row)."""
        if self.sites is None:
            return system.selector(self.at)[None, :], np.zeros(len(self.orders))
        names = sorted(set(self.sites)) or [self.at]
        rows = np.array([system.selector(name) for name in names])
        return rows, np.array([float(names.index(d)) for d in self.sites])

    def phase_array(self) -> np.ndarray:
        """(h,) each harmonic's phase ψ [rad] of A·cos(order·φ + ψ) (0 without ``phases``)."""
        if self.phases is None:
            return np.zeros(len(self.orders))
        return np.asarray(self.phases, dtype=float)

    def harmonic_values(self, t: float) -> np.ndarray:
        """(h,) each harmonic's torque A_h(Ω(t))·cos(n_h·φ(t) + ψ_h) [N·m] at time t [s]."""
        grid, table = self.amplitude_table()
        rpm, phase = float(self.rpm_at(t)), float(self.angle(t))
        amps = np.array([np.interp(rpm, grid, row) for row in table])
        return amps * np.cos(np.asarray(self.orders) * phase + self.phase_array())

    @property
    def speed(self) -> float:
        """Crank speed at the start Ω₀ [rad/s]."""
        return 2.0 * np.pi * self.rpm / 60.0

    @property
    def acceleration(self) -> float:
        """Crank acceleration α [rad/s²]."""
        return 2.0 * np.pi * self.ramp / 60.0

    def rpm_at(self, t: np.ndarray | float) -> np.ndarray:
        """Crank speed [rpm] at time t [s]."""
        return self.rpm + self.ramp * np.asarray(t, dtype=float)

    def angle(self, t: np.ndarray | float) -> np.ndarray:
        """Crank angle φ(t) = Ω₀·t + ½·α·t² [rad] about the start."""
        t = np.asarray(t, dtype=float)
        return self.speed * t + 0.5 * self.acceleration * t**2

    def amplitude_table(self) -> tuple[np.ndarray, np.ndarray]:
        """(g,) [rpm] and (h, g) [N·m]: the table, or ``amplitudes`` as a one-column table."""
        if self.table is None or self.table_rpm is None:
            return np.array([self.rpm]), np.asarray(self.amplitudes, dtype=float)[:, None]
        return np.asarray(self.table_rpm, dtype=float), np.asarray(self.table, dtype=float)

    def torque(self, t: np.ndarray) -> np.ndarray:
        """T(t) − T_m [N·m] at the engine DOF: the step and the harmonics (module docstring)."""
        t = np.asarray(t, dtype=float)
        grid, table = self.amplitude_table()
        rpm, phase = self.rpm_at(t), self.angle(t)
        out = np.zeros_like(t)
        for order, row in zip(self.orders, table, strict=True):
            out = out + np.interp(rpm, grid, row) * np.cos(order * phase)
        if self.step is not None:
            out = out + self.step.delta * self.step.factor(t)
        return out


def mean_forces(model: TimeModel, ex: Excitation) -> np.ndarray:
    """(n,) constant generalised force [N·m]: mean engine torque, the further mean torques at
    their DOFs (``ex.means``, F = Σ T_j·s_j with s_j the DOF's selector row: virtual work),
    mean drag, and the road load.

    The load makes the mean force orthogonal to the rigid-body mode φ that moves the engine,
    φᵀ·F = 0, so the mean rotation neither speeds up nor slows down.
    """
    system = model.system
    F = system.selector(ex.at) * ex.mean_torque
    for dof, torque in ex.means:
        F = F + system.selector(dof) * torque
    if model.S_w.shape[0]:
        F = F + model.S_w.T @ model.drag.torque(ex.speed * model.ratio_w)
    return balanced(model, ex, F)


def step_force(model: TimeModel, ex: Excitation) -> np.ndarray:
    """(n,) the tip-in/tip-out's full torque step at the engine, balanced by the road load as
    :func:`mean_forces` is (the vehicle takes the step: its speed is held) [N·m]."""
    if ex.step is None:
        return np.zeros(model.n)
    return balanced(model, ex, model.system.selector(ex.at) * ex.step.delta)


def balanced(model: TimeModel, ex: Excitation, F: np.ndarray) -> np.ndarray:
    """F plus the road load at ``ex.load_at`` that makes φᵀ·F = 0 for the rigid-body mode φ
    that moves the engine [N·m]."""
    system = model.system
    phi = rigid_modes(model)
    engine = system.selector(ex.at)
    moving = phi[:, np.abs(engine @ phi) > 0.0]
    if moving.shape[1] == 0:
        return F
    power = float(moving[:, 0] @ F)
    if abs(power) <= 1e-12 * max(1.0, float(np.abs(F).max())):
        return F
    if ex.load_at is None:
        raise ModelError(
            "a mean torque or drag would accelerate the driveline: name the DOF that takes the "
            "road load (the 'vehicle' role)"
        )
    s = system.selector(ex.load_at)
    if abs(s @ moving[:, 0]) == 0.0:
        raise ModelError(f"the road load at {ex.load_at!r} cannot balance the engine torque")
    return F - s * power / float(s @ moving[:, 0])


def applied_drag(model: TimeModel, ex: Excitation) -> np.ndarray:
    """(n,) the drag torques at the start speed without vibration, Sᵀ·T_d(Ω₀·r_w) [N·m]: part
    of the mean force of :func:`mean_forces`, and applied by the drag law of the right-hand
    side, which must therefore not find it in its constant force too."""
    if not model.S_w.shape[0]:
        return np.zeros(model.n)
    return model.S_w.T @ model.drag.torque(ex.speed * model.ratio_w)


def _solve_balanced(model: TimeModel, K: np.ndarray, F: np.ndarray) -> np.ndarray:
    """θ with K·θ = F and Φᵀ·M·θ = 0 (no rigid-body part), by a bordered solve."""
    phi = rigid_modes(model)
    MP = model.system.M @ phi
    r = phi.shape[1]
    A = np.block([[K, MP], [MP.T, np.zeros((r, r))]])
    sol = np.linalg.solve(A, np.concatenate([F, np.zeros(r)]))
    return sol[: model.n]


def static_state(model: TimeModel, F: np.ndarray, iterations: int = 50) -> np.ndarray:
    """(n,) static deflection [rad] under the constant force F, nonlinear laws included.

    Each piecewise-linear law is exact as an affine one on its segment: a backlash mesh in
    contact on side s is k·(x − s·b), a staged spring T(δ₀) + k_t·(δ − δ₀). The segments are
    updated until they repeat (a few iterations for a piecewise-linear curve).
    """
    b = model.backlash.half
    side = np.zeros_like(b)
    delta = np.zeros(model.D_s.shape[0])
    kb = model.backlash.stiffness
    for _ in range(iterations):
        k_t = model.staged.tangent(delta) if delta.size else np.zeros(0)
        t0 = model.staged.force(delta, np.zeros_like(delta)) if delta.size else np.zeros(0)
        K = model.K + model.D_b.T @ (kb[:, None] * model.D_b)
        K = K + model.D_s.T @ (k_t[:, None] * model.D_s)
        rhs = F + model.D_b.T @ (kb * side * b) + model.D_s.T @ (k_t * delta - t0)
        theta = _solve_balanced(model, K, rhs)
        x = model.D_b @ theta
        force = kb * (x - side * b)
        new_side = np.where(np.abs(force) > 1e-9 * kb * np.maximum(b, 1e-12), np.sign(force), 0.0)
        new_delta = model.D_s @ theta
        same_stage = all(
            c.stage(new_delta[j]) == c.stage(delta[j]) for j, c in enumerate(model.staged.curves)
        )
        if np.array_equal(new_side, side) and same_stage:
            return theta
        side, delta = np.where(side == 0.0, new_side, side), new_delta
    raise ModelError("the static operating point did not settle on the piecewise-linear laws")


def linear_steady(
    model: TimeModel, ex: Excitation, t: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Harmonic part of the linear steady state at time t: θ_h (n,) [rad], θ̇_h (n,) [rad/s]."""
    system = model.system
    rows, group = ex.force_rows(system)
    C = model.C + model.C_contact
    theta = np.zeros(model.n)
    omega = np.zeros(model.n)
    for k, (order, amp) in enumerate(zip(ex.orders, ex.amplitudes, strict=True)):
        w = order * ex.speed
        Z = model.K_tangent - w**2 * system.M + 1j * w * C
        H = np.linalg.solve(Z, rows[int(group[k])])
        phasor = amp * H * np.exp(1j * w * t)
        if ex.phases is not None:
            phasor = phasor * np.exp(1j * ex.phase_array()[k])
        theta += phasor.real
        omega += (1j * w * phasor).real
    return theta, omega


def make_rhs(model: TimeModel, ex: Excitation, F_mean: np.ndarray) -> Callable:
    """ẏ(t, y) for y = [θ, θ̇] (2n,): one matrix product for the linear part, the nonlinear
    laws on arrays of all their elements, their generalised forces through Dᵀ. ``F_mean`` is
    the constant force without the drag (:func:`applied_drag`), which the drag law adds."""
    system = model.system
    n = model.n
    Minv = np.linalg.inv(system.M)
    A = -np.hstack([Minv @ model.K, Minv @ model.C])
    f_mean = Minv @ F_mean
    f_exc = Minv @ system.selector(ex.at)
    f_step = Minv @ step_force(model, ex)
    harmonics = replace(ex, step=None)
    Db, Ds, Sw = model.D_b, model.D_s, model.S_w
    Bb, Bs, Bw = Minv @ Db.T, Minv @ Ds.T, Minv @ Sw.T
    backlash, staged, drag = model.backlash, model.staged, model.drag
    ratio_w, speed0, alpha = model.ratio_w, ex.speed, ex.acceleration
    has_b, has_s, has_w = Db.shape[0] > 0, Ds.shape[0] > 0, Sw.shape[0] > 0
    out = np.empty(2 * n)

    if ex.sites is not None:  # harmonics at several DOFs, with phases
        rows, group = ex.force_rows(system)
        f_sites = Minv @ rows.T[:, group.astype(int)]  # (n, h)

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        th, om = y[:n], y[n:]
        if ex.sites is None:
            acc = A @ y + f_mean + f_exc * float(harmonics.torque(np.array(t)))
        else:
            acc = A @ y + f_mean + f_sites @ harmonics.harmonic_values(t)
        if ex.step is not None:
            acc += f_step * float(ex.step.factor(t))
        if has_b:
            acc -= Bb @ backlash.force(Db @ th, Db @ om)
        if has_s:
            acc -= Bs @ staged.force(Ds @ th, Ds @ om)
        if has_w:
            acc += Bw @ drag.torque((speed0 + alpha * t) * ratio_w + Sw @ om)
        out[:n] = om
        out[n:] = acc
        return out.copy()

    return rhs


@dataclass(frozen=True)
class TimeHistory:
    """One integration: every accepted step of the integrator.

    t : (s,) [s]; theta, omega : (n, s) [rad], [rad/s] about the mean rotation. settle [s]: the
    start the metrics skip. integrator : method and tolerances. wall_s : wall-clock time of
    the integration itself [s] (the steps and the located events). events : the located
    contact events (:mod:`.events`), from which impacts are counted. start_s : wall-clock
    time of the start [s] (mean forces, static and linear steady state); load_s : of loading
    the compiled kernel [s] (numba's cache read, or its compile on a first run).
    """

    model: TimeModel
    excitation: Excitation
    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    settle: float
    integrator: str
    method: str
    rtol: float
    nfev: int
    wall_s: float
    events: ContactEvents | None = None
    start_s: float = 0.0
    load_s: float = 0.0

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def steady(self) -> np.ndarray:
        """Boolean mask of the samples after the settling time."""
        return self.t >= self.settle

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second of the integration (``wall_s``: the steps
        and the located events; not the start, the kernel load, the metrics or the outputs)."""
        return self.duration / self.wall_s


def simulate(
    model: TimeModel,
    ex: Excitation,
    duration: float,
    settle: float,
    *,
    method: str = "RK45",
    rtol: float = 1e-6,
    start: tuple[np.ndarray, np.ndarray] | None = None,
    max_step: float = np.inf,
) -> TimeHistory:
    """Integrate ``duration`` [s]; the metrics skip ``settle`` [s].

    ``method`` is a scipy ``solve_ivp`` method (RK45, DOP853, Radau, LSODA) or ``"DP54-numba"``,
    the same Dormand–Prince pair compiled (:mod:`.kernel`, needs numba).

    atol is rtol·1e-3 rad on angles and rtol·1 rad/s on speeds. ``start`` overrides the linear
    steady start (θ, θ̇). Every contact entry and exit of a backlash mesh is located as an
    event and the integration restarted there (:mod:`.events`), so that the error follows
    rtol; every accepted step and every event is kept.
    """
    if not (duration > 0.0 and 0.0 <= settle < duration):
        raise ModelError(f"need duration > settle >= 0 s, got {duration:g} and {settle:g}")
    began = time.perf_counter()
    F = mean_forces(model, ex)
    if start is None:
        theta_s = static_state(model, F)
        th, om = linear_steady(model, ex)
        start = (theta_s + th, om)
    y0 = np.concatenate(start)
    F = F - applied_drag(model, ex)  # the right-hand sides apply the whole drag law themselves
    n = model.n
    atol = np.concatenate([np.full(n, 1e-3 * rtol), np.full(n, rtol)])
    tolerances = f"rtol {rtol:g}, atol {1e-3 * rtol:g} rad / {rtol:g} rad/s"
    start_s = time.perf_counter() - began
    if method == COMPILED:
        from . import kernel

        mode = initial_modes(model, y0[:n], y0[n:])
        params = kernel.pack(model, ex, F)
        load_s = kernel.load(params, y0, rtol, atol, mode)
        began = time.perf_counter()
        t, y, nfev, rows = kernel.integrate(params, y0, duration, rtol, atol, mode)
        wall = time.perf_counter() - began
        text = f"Dormand-Prince 5(4) compiled with numba, contact events located, {tolerances}"
        return TimeHistory(
            model, ex, t, y[:n], y[n:], settle, text, method, rtol, nfev, wall,
            ContactEvents.from_rows(rows), start_s, load_s,
        )  # fmt: skip
    began = time.perf_counter()
    free = replace(model, D_b=np.zeros((0, n)))  # the meshes' forces are added per piece
    pieces = integrate_pieces(
        model, make_rhs(free, ex, F), y0, duration, method, rtol, atol, penalty_event(model),
        max_step=max_step,
    )  # fmt: skip
    wall = time.perf_counter() - began
    t, y = np.concatenate(pieces.ts), np.concatenate(pieces.ys, axis=1)
    text = f"scipy solve_ivp {method}, contact events located, {tolerances}"
    return TimeHistory(
        model, ex, t, y[:n], y[n:], settle, text, method, rtol, pieces.nfev, wall,
        ContactEvents.from_rows(pieces.rows), start_s,
    )  # fmt: skip
