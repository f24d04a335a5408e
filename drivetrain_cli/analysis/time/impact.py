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

Between events the motion is integrated by scipy's ``solve_ivp``; every contact entry, exit and
impact is located as an event (:mod:`.events`) and restarts it, so this law is exact in its
impacts (a flight or a contact shorter than one step is not lost) but slower than the compiled
penalty law. The impacts are counted from the event list.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ...errors import ModelError
from .events import BOUNCE, ENTRY, EXIT, ContactEvents, integrate_pieces, through_flank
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


def restitution_event(model: TimeModel, law: ImpactLaw) -> Callable:
    """``on_event`` (:func:`.events.integrate_pieces`) of the restitution law: a free mesh
    reaching flank s at v⁻ >= v_c bounces (v⁺ = −e·v⁻) and stays free; slower, it is captured
    into contact; one in contact is released when its contact force falls to zero; a free mesh
    past its flank (after a damped release) whose force turns positive is in contact again."""
    n = model.n
    Minv = np.linalg.inv(model.system.M)
    m_inv = np.einsum("ki,ij,kj->k", model.D_b, Minv, model.D_b)

    def handle(t, y, mode, j, s):
        d = model.D_b[j]
        v = s * float(d @ y[n:])  # approach speed
        if mode[j] != 0.0:
            mode[j] = 0.0
            return y, mode, [(t, j, s, EXIT, v, False)]
        if not through_flank(model, j, v):
            mode[j] = s
            return y, mode, [(t, j, s, ENTRY, v, False)]
        if v < law.capture_speed:
            mode[j] = s
            return y, mode, [(t, j, s, ENTRY, v, True)]
        y = y.copy()
        y[n:] -= (1.0 + law.restitution) * (s * v) * (Minv @ d) / m_inv[j]
        return y, mode, [(t, j, s, BOUNCE, v, True)]

    return handle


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
    events, atol as :func:`..integrate.simulate`. ``start`` overrides the linear steady start.
    Every contact entry, exit and bounce is located (:mod:`.events`); the impacts are those of
    the event list."""
    if not (duration > 0.0 and 0.0 <= settle < duration):
        raise ModelError(f"need duration > settle >= 0 s, got {duration:g} and {settle:g}")
    n = model.n
    F = mean_forces(model, ex)
    if start is None:
        th, om = linear_steady(model, ex)
        start = (static_state(model, F) + th, om)
    y = np.concatenate(start).astype(float)
    free = replace(model, D_b=np.zeros((0, n)))  # the meshes' forces are added per piece
    base = make_rhs(free, ex, F - applied_drag(model, ex))
    atol = np.concatenate([np.full(n, 1e-3 * rtol), np.full(n, rtol)])
    began = time.perf_counter()
    pieces = integrate_pieces(
        model, base, y, duration, "DOP853", rtol, atol, restitution_event(model, law),
        max_events=MAX_EVENTS,
    )  # fmt: skip
    wall = time.perf_counter() - began
    t_all, y_all = np.concatenate(pieces.ts), np.concatenate(pieces.ys, axis=1)
    text = (
        f"event-driven impacts (restitution {law.restitution:g}, capture speed "
        f"{law.capture_speed:g} m/s), scipy solve_ivp DOP853 between events, rtol {rtol:g}"
    )
    found = ContactEvents.from_rows(pieces.rows)
    history = TimeHistory(
        model, ex, t_all, y_all[:n], y_all[n:], settle, text, "event-driven", rtol,
        pieces.nfev, wall, found,
    )  # fmt: skip
    hits = found.impact
    events = ImpactEvents(
        found.times[hits], found.mesh[hits], found.side[hits], found.speed[hits],
        found.kind[hits] == ENTRY,
    )  # fmt: skip
    return history, events
