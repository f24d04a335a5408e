"""The harmonic-balance forcing of a config's ``sources:``: every source's harmonics at its own
DOF with its phase, as the time model applies them (:meth:`~..time.integrate.Excitation.
harmonic_values`).

A harmonic A·cos(o·φ + ψ) [N·m] of order o [per rev of the speed reference] at base order b
(o = k·b) and crank angle φ = Ω·t is A·cos(k·ω·t + ψ) at base frequency ω = b·Ω, whose Fourier
coefficients on the basis x = Q₀ + Σ Q_{2k−1}·cos(kωt) + Q_{2k}·sin(kωt) (:mod:`.fourier`) are
A·cos ψ on the cosine and −A·sin ψ on the sine of harmonic k.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...errors import ModelError
from ..time.integrate import Excitation, mean_forces
from ..time.model import TimeModel

Forcing = Callable[[float], np.ndarray]


def source_forcing(
    model: TimeModel, excitation_at: Callable[[float], Excitation], base_order: float, H: int
) -> Forcing:
    """ω [rad/s] → coefficients (2H + 1, n) [N·m] of ``excitation_at(rpm)`` at rpm =
    ω/base_order·30/π: the mean force at that speed (mean torque, drag, road load) and each
    harmonic at its site (``Excitation.sites``; None: at ``at``) with its phase, at harmonic
    order/base_order, which must be a whole number from 1 to H."""

    def forcing(w: float) -> np.ndarray:
        ex = excitation_at(w / base_order * 30.0 / np.pi)
        F = np.zeros((2 * H + 1, model.n))
        F[0] = mean_forces(model, ex)
        rows, group = ex.force_rows(model.system)
        phases = ex.phase_array()
        for j, (order, amp) in enumerate(zip(ex.orders, ex.amplitudes, strict=True)):
            k = round(float(order) / base_order)
            if not (1 <= k <= H and abs(order / base_order - k) <= 1e-9 * k):
                raise ModelError(
                    f"order {order:g} is not a harmonic 1 to {H} of the base order {base_order:g}"
                )
            e = rows[int(group[j])]
            F[2 * k - 1] += amp * np.cos(phases[j]) * e
            F[2 * k] -= amp * np.sin(phases[j]) * e
        return F

    return forcing
