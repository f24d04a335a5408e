"""Excitation, operating point, linear steady start and the integration of a :class:`TimeModel`.

The engine torque at the engine DOF is T(t) = T_m + Σ_n A_n·cos(n·Ω·t) [N·m], orders n [per
rev] at crank speed Ω = 2π·rpm/60 [rad/s], every harmonic in cosine phase at t = 0 (the config
gives no phases). A road load at the vehicle DOF balances the mean power of the engine torque and
the drag (speed held: the mean rotation does not accelerate). The run starts from the linear
steady state θ = θ_s + Re Σ_n A_n·H_n·e^{inΩt}, H_n = (K_t − ω_n²M + iω_nC)⁻¹·e the receptance of
the tangent model (backlash meshes in contact, paper Eqs 29-30), so transients are short, and
the first ``settle`` seconds are discarded by the metrics.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...errors import ModelError
from .model import TimeModel, rigid_modes

COMPILED = "DP54-numba"  # the optional compiled integrator (analysis/time/kernel.py)


@dataclass(frozen=True)
class Excitation:
    """Engine torque at DOF ``at``: mean ``mean_torque`` [N·m] and harmonics at ``rpm``.

    orders : (h,) [per rev]; amplitudes : (h,) 0-peak [N·m] at this speed. ``load_at`` is the
    DOF that takes the road load (the vehicle role); None if no mean power needs balancing.
    """

    at: str
    rpm: float
    mean_torque: float
    orders: np.ndarray
    amplitudes: np.ndarray
    load_at: str | None = None

    @property
    def speed(self) -> float:
        """Mean crank speed Ω [rad/s]."""
        return 2.0 * np.pi * self.rpm / 60.0


def mean_forces(model: TimeModel, ex: Excitation) -> np.ndarray:
    """(n,) constant generalised force [N·m]: mean engine torque, mean drag, and the road load.

    The load makes the mean force orthogonal to the rigid-body mode φ that moves the engine,
    φᵀ·F = 0, so the mean rotation neither speeds up nor slows down.
    """
    system = model.system
    F = system.selector(ex.at) * ex.mean_torque
    if model.S_w.shape[0]:
        F = F + model.S_w.T @ model.drag.torque(ex.speed * model.ratio_w)
    phi = rigid_modes(model)
    engine = system.selector(ex.at)
    moving = phi[:, np.abs(engine @ phi) > 0.0]
    if moving.shape[1] == 0:
        return F
    power = float(moving[:, 0] @ F)
    if abs(power) <= 1e-12 * max(1.0, abs(ex.mean_torque)):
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
    e = system.selector(ex.at)
    C = model.C + model.C_contact
    theta = np.zeros(model.n)
    omega = np.zeros(model.n)
    for order, amp in zip(ex.orders, ex.amplitudes, strict=True):
        w = order * ex.speed
        Z = model.K_tangent - w**2 * system.M + 1j * w * C
        H = np.linalg.solve(Z, e)
        phasor = amp * H * np.exp(1j * w * t)
        theta += phasor.real
        omega += (1j * w * phasor).real
    return theta, omega


def make_rhs(model: TimeModel, ex: Excitation, F_mean: np.ndarray) -> Callable:
    """ẏ(t, y) for y = [θ, θ̇] (2n,): one matrix product for the linear part, the nonlinear
    laws on arrays of all their elements, their generalised forces through Dᵀ."""
    system = model.system
    n = model.n
    Minv = np.linalg.inv(system.M)
    A = -np.hstack([Minv @ model.K, Minv @ model.C])
    f_mean = Minv @ F_mean
    f_exc = Minv @ system.selector(ex.at)
    w = np.asarray(ex.orders, dtype=float) * ex.speed
    amps = np.asarray(ex.amplitudes, dtype=float)
    Db, Ds, Sw = model.D_b, model.D_s, model.S_w
    Bb, Bs, Bw = Minv @ Db.T, Minv @ Ds.T, Minv @ Sw.T
    backlash, staged, drag = model.backlash, model.staged, model.drag
    base_w = ex.speed * model.ratio_w
    has_b, has_s, has_w = Db.shape[0] > 0, Ds.shape[0] > 0, Sw.shape[0] > 0
    out = np.empty(2 * n)

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        th, om = y[:n], y[n:]
        acc = A @ y + f_mean + f_exc * (amps @ np.cos(w * t))
        if has_b:
            acc -= Bb @ backlash.force(Db @ th, Db @ om)
        if has_s:
            acc -= Bs @ staged.force(Ds @ th, Ds @ om)
        if has_w:
            acc += Bw @ drag.torque(base_w + Sw @ om)
        out[:n] = om
        out[n:] = acc
        return out.copy()

    return rhs


@dataclass(frozen=True)
class TimeHistory:
    """One integration: every accepted step of the integrator.

    t : (s,) [s]; theta, omega : (n, s) [rad], [rad/s] about the mean rotation. settle [s]: the
    start the metrics skip. integrator : method and tolerances. wall_s : wall-clock time [s].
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

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def steady(self) -> np.ndarray:
        """Boolean mask of the samples after the settling time."""
        return self.t >= self.settle

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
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
    steady start (θ, θ̇). Every accepted step is kept, so that contacts are resolved as finely
    as the error control resolved them.
    """
    if not (duration > 0.0 and 0.0 <= settle < duration):
        raise ModelError(f"need duration > settle >= 0 s, got {duration:g} and {settle:g}")
    F = mean_forces(model, ex)
    if start is None:
        theta_s = static_state(model, F)
        th, om = linear_steady(model, ex)
        start = (theta_s + th, om)
    y0 = np.concatenate(start)
    n = model.n
    atol = np.concatenate([np.full(n, 1e-3 * rtol), np.full(n, rtol)])
    tolerances = f"rtol {rtol:g}, atol {1e-3 * rtol:g} rad / {rtol:g} rad/s"
    began = time.perf_counter()
    if method == COMPILED:
        from . import kernel

        t, y, nfev = kernel.integrate(kernel.pack(model, ex, F), y0, duration, rtol, atol)
        wall = time.perf_counter() - began
        text = f"Dormand-Prince 5(4) compiled with numba, {tolerances}"
        return TimeHistory(model, ex, t, y[:n], y[n:], settle, text, method, rtol, nfev, wall)
    from scipy.integrate import solve_ivp

    rhs = make_rhs(model, ex, F)
    sol = solve_ivp(
        rhs, (0.0, duration), y0, method=method, rtol=rtol, atol=atol, max_step=max_step
    )
    wall = time.perf_counter() - began
    if not sol.success:
        raise ModelError(f"the integration failed: {sol.message}")
    text = f"scipy solve_ivp {method}, {tolerances}"
    return TimeHistory(
        model, ex, sol.t, sol.y[:n], sol.y[n:], settle, text, method, rtol, int(sol.nfev), wall
    )
