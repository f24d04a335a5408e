"""Event-driven impacts of the backlash meshes: Newton's restitution law with sticking.

The second choice to the penalty law of :class:`~drivetrain_cli.model.nonlinear.BacklashMeshes`.
Each mesh is free (no force in its clearance) or in persistent contact on one flank (the
penalty law of that flank: the mesh stiffness and its contact damper). A free mesh reaching a
flank, s·x = b, with approach speed v = s·ẋ is an impact: if v ≥ v_c (the capture speed) the
flanks separate again by the impulse P along the mesh row d that reverses the approach speed
with the coefficient of restitution e, v⁺ = −e·v⁻,

    Δθ̇ = −(1 + e)·v⁻·M⁻¹·d / (dᵀ·M⁻¹·d),

which loses the kinetic energy ½·m_e·(1 − e²)·v⁻² of the relative motion (m_e = 1/(dᵀM⁻¹d)),
i.e. the relative kinetic energy falls by e² per impact (Pfeiffer & Glocker, Multibody Dynamics
with Unilateral Contacts, Wiley 1996, §6; Brogliato, Nonsmooth Mechanics, 2nd ed., 1999, §4.2).
Below v_c the wheel sticks: the mesh stays in contact through its stiffness until the contact
force k·(s·x − b) + c·s·ẋ falls to zero, when it is free again. The capture speed ends the
accumulation of ever smaller impacts (a Zeno sequence) that a pure restitution law has.

Between events the motion is integrated by scipy's ``solve_ivp`` with event location; every
event restarts it, so this law is exact in its impacts but slower than the compiled penalty law.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ...errors import ModelError
from .integrate import (
    Excitation,
    TimeHistory,
    applied_drag,
    linear_steady,
    make_rhs,
    mean_forces,
    static_state,
)
from .model import TimeModel

MAX_EVENTS = 1_000_000


@dataclass(frozen=True)
class ImpactLaw:
    """Restitution e [-] in [0, 1] and capture speed v_c [m/s] > 0 along the line of action."""

    restitution: float
    capture_speed: float

    def __post_init__(self) -> None:
        if not (0.0 <= self.restitution <= 1.0 and self.capture_speed > 0.0):
            raise ModelError("the impact law needs 0 <= e <= 1 and a capture speed > 0 m/s")


@dataclass(frozen=True)
class ImpactEvents:
    """The impacts of an event-driven run: times (i,) [s], mesh index (i,), flank s (i,),
    approach speeds v⁻ (i,) [m/s], and whether each one captured the wheel (i,) bool."""

    times: np.ndarray
    mesh: np.ndarray
    side: np.ndarray
    speed: np.ndarray
    captured: np.ndarray


def _events(model: TimeModel, state: np.ndarray) -> list:
    """Event functions of the current contact states (0 free, ±1 in contact on that flank)."""
    n = model.n
    out = []
    for j, s in enumerate(state):
        d = model.D_b[j]
        b = float(model.backlash.half[j])
        if s == 0:
            for side in (1.0, -1.0):

                def hit(t, y, d=d, b=b, side=side):
                    return side * (d @ y[:n]) - b

                hit.terminal, hit.direction = True, 1.0
                out.append((hit, ("impact", j, side)))
        else:
            k, c = float(model.backlash.stiffness[j]), float(model.backlash.damping[j])

            def release(t, y, d=d, b=b, s=s, k=k, c=c):
                return k * (s * (d @ y[:n]) - b) + c * s * (d @ y[n:])

            release.terminal, release.direction = True, -1.0
            out.append((release, ("release", j, s)))
    return out


def simulate_impacts(
    model: TimeModel,
    ex: Excitation,
    duration: float,
    settle: float,
    law: ImpactLaw,
    *,
    rtol: float = 1e-8,
    start: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[TimeHistory, ImpactEvents]:
    """Integrate ``duration`` [s] with event-driven impacts (module docstring); DOP853 between
    events, atol as :func:`..integrate.simulate`. ``start`` overrides the linear steady start."""
    from scipy.integrate import solve_ivp

    if not (duration > 0.0 and 0.0 <= settle < duration):
        raise ModelError(f"need duration > settle >= 0 s, got {duration:g} and {settle:g}")
    n = model.n
    F = mean_forces(model, ex)
    if start is None:
        th, om = linear_steady(model, ex)
        start = (static_state(model, F) + th, om)
    y = np.concatenate(start).astype(float)
    free = replace(model, D_b=np.zeros((0, n)))  # the meshes' forces are added below
    base = make_rhs(free, ex, F - applied_drag(model, ex))
    Minv = np.linalg.inv(model.system.M)
    B = Minv @ model.D_b.T
    m_inv = np.einsum("ki,ij,kj->k", model.D_b, Minv, model.D_b)
    x0 = model.D_b @ y[:n]
    state = np.where(np.abs(x0) > model.backlash.half, np.sign(x0), 0.0)
    atol = np.concatenate([np.full(n, 1e-3 * rtol), np.full(n, rtol)])
    ts, ys, rec = [np.array([0.0])], [y[:, None]], []
    t, nfev = 0.0, 0
    began = time.perf_counter()
    for _ in range(MAX_EVENTS):
        on = state != 0.0

        def rhs(tt, yy, on=on):
            out = base(tt, yy)
            if on.any():
                f = model.backlash.force(model.D_b[on] @ yy[:n], model.D_b[on] @ yy[n:])
                out[n:] -= B[:, on] @ f
            return out

        found = _events(model, state)
        sol = solve_ivp(
            rhs, (t, duration), y, method="DOP853", rtol=rtol, atol=atol,
            events=[f for f, _ in found] or None,
        )  # fmt: skip
        nfev += int(sol.nfev)
        if sol.status == -1:
            raise ModelError(f"the integration failed: {sol.message}")
        ts.append(sol.t[1:])
        ys.append(sol.y[:, 1:])
        if sol.status == 0:
            break
        k = min(
            (i for i, te in enumerate(sol.t_events) if te.size), key=lambda i: sol.t_events[i][0]
        )
        kind, j, side = found[k][1]
        t, y = float(sol.t_events[k][0]), sol.y_events[k][0].copy()
        if kind == "release":
            state[j] = 0.0
        else:
            v = side * float(model.D_b[j] @ y[n:])  # approach speed > 0
            captured = v < law.capture_speed
            if captured:
                state[j] = side
            else:
                y[n:] -= (1.0 + law.restitution) * (side * v) * Minv @ model.D_b[j] / m_inv[j]
            rec.append((t, j, side, v, captured))
        ts.append(np.array([t]))
        ys.append(y[:, None])
    else:
        raise ModelError(f"more than {MAX_EVENTS} impact events: raise the capture speed")
    wall = time.perf_counter() - began
    t_all, y_all = np.concatenate(ts), np.concatenate(ys, axis=1)
    text = (
        f"event-driven impacts (restitution {law.restitution:g}, capture speed "
        f"{law.capture_speed:g} m/s), scipy solve_ivp DOP853 between events, rtol {rtol:g}"
    )
    history = TimeHistory(
        model, ex, t_all, y_all[:n], y_all[n:], settle, text, "event-driven", rtol, nfev, wall
    )
    cols = list(zip(*rec, strict=True)) if rec else [[]] * 5
    events = ImpactEvents(
        np.array(cols[0], dtype=float), np.array(cols[1], dtype=int),
        np.array(cols[2], dtype=float), np.array(cols[3], dtype=float),
        np.array(cols[4], dtype=bool),
    )  # fmt: skip
    return history, events
