"""Coupling torques of a time history: T(t) = k·d·θ(t) + c·d·θ̇(t) of a linear coupling (a pure
damper's k = 0: T = c·d·θ̇, :func:`~..coupling_torque.damper_row`).

θ is the integrator's angle about the mean rotation, static wind-up included, so T is the whole
torque the coupling carries [N·m, or N along the line of action for a mesh] (Den Hartog,
Mechanical Vibrations, 1985, §2.5), with the coupling's own damper c; the config's modal
damping is not attributed to any coupling. Its order spectrum is taken as
:func:`~.metrics.order_spectrum` takes the angles': the steady part resampled on whole
revolutions, FFT, 0-peak amplitudes.

Backlash meshes and staged springs follow their nonlinear laws in the time model; their torque
is not the linear k·d·θ, so they are refused here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...errors import ModelError
from ..coupling_torque import CouplingRow, coupling_rows
from ..results import serializable
from .integrate import TimeHistory
from .model import TimeModel

MAX_ORDER = 64.0
"""Highest order [per rev] kept of a torque's spectrum in the results."""


@serializable
@dataclass(frozen=True, eq=False)
class TorqueTrace:
    """One coupling's torque in one run: rpm [rpm]; minimum, maximum, mean [unit] over the
    steady part; orders (m,) [per rev] and amplitude (m,) [unit, 0-peak] up to
    :data:`MAX_ORDER`; unit "N*m" or "N"."""

    coupling: str
    unit: str
    rpm: float
    minimum: float
    maximum: float
    mean: float
    orders: np.ndarray
    amplitude: np.ndarray

    def to_dict(self) -> dict:
        return {
            "coupling": self.coupling,
            "unit": self.unit,
            "rpm": self.rpm,
            "min": self.minimum,
            "max": self.maximum,
            "mean": self.mean,
            "orders": self.orders,
            "amplitude": self.amplitude,
        }


def time_rows(model: TimeModel, names: Sequence[str]) -> tuple[CouplingRow, ...]:
    """The rows of the linear couplings ``names`` of ``model``; a backlash mesh or a staged
    spring is refused with the couplings that can be read."""
    refused = {n: "is a backlash mesh (a dead zone in the time model)" for n in model.names_b}
    refused |= {
        n: "is a staged spring (its torque-angle curve in the time model)" for n in model.names_s
    }
    nonlinear = set(refused)
    for name in names:
        if name in nonlinear:
            linear = [s.name for s in model.system.springs if s.name not in nonlinear]
            linear += [r.name for r in model.dampers]
            allowed = ", ".join(repr(s) for s in linear) or "none"
            raise ModelError(
                f"coupling {name!r} {refused[name]}: its torque is not k·Δθ + c·Δθ̇; couplings "
                f"whose torque history can be read: {allowed}"
            )
    return coupling_rows(model.system, names, dampers={r.name: r for r in model.dampers})


def torque_history(row: CouplingRow, history: TimeHistory) -> np.ndarray:
    """(s,) T(t) = k·d·θ + c·d·θ̇ [N·m or N] on the integrator's steps."""
    return row.stiffness * (row.deflection @ history.theta) + row.damping * (
        row.deflection @ history.omega
    )


def torque_trace(row: CouplingRow, history: TimeHistory, points_per_rev: int = 256) -> TorqueTrace:
    """Extremes, mean and order spectrum of ``row``'s torque over the steady part."""
    keep = history.steady
    t, y = history.t[keep], torque_history(row, history)[keep]
    period = 2.0 * np.pi / history.excitation.speed
    revs = int(np.floor((t[-1] - t[0]) / period))
    orders, amplitude = np.zeros(0), np.zeros(0)
    if revs >= 1:
        m = revs * points_per_rev
        grid = t[0] + np.arange(m) * (revs * period / m)
        u = np.interp(grid, t, y)
        spec = np.abs(np.fft.rfft(u - u.mean())) * (2.0 / m)
        orders = np.arange(spec.size) / revs
        amplitude = spec
        inside = orders <= MAX_ORDER
        orders, amplitude = orders[inside], amplitude[inside]
    return TorqueTrace(
        row.name,
        row.unit,
        float(history.excitation.rpm),
        float(y.min()),
        float(y.max()),
        float(y.mean()),
        orders,
        amplitude,
    )
