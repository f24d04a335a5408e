"""Damping models for forced response (paper Eq 29).

The paper assumes 5 % modal damping on all modes and builds C from the normal modal matrix
(its refs 11, 16): C = M·Φ·diag(2·ζr·ωr)·Φᵀ·M for mass-normalised Φ. Rayleigh damping
C = α·M + β·K gives ζr = α/(2ωr) + β·ωr/2 (Clough & Penzien, Dynamics of Structures, 2nd ed.,
1993, ch. 12, proportional damping matrices).
Rigid-body modes are never damped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .modal import ModalResult
from .results import serializable


@serializable
@dataclass(frozen=True)
class ModalDamping:
    """Modal damping ratios ζ [-]: one value for every elastic mode, or one per elastic mode.

    ``ModalDamping(0.05)`` and ``ModalDamping([0.02, 0.05])`` are both accepted; ``ratios`` is
    always stored as a tuple of floats.
    """

    ratios: tuple[float, ...] = (0.05,)

    def __post_init__(self) -> None:
        ratios = self.ratios
        values = (ratios,) if np.ndim(ratios) == 0 else tuple(np.ravel(ratios))
        try:
            if any(isinstance(v, str | bytes) for v in values):
                raise TypeError
            object.__setattr__(self, "ratios", tuple(float(v) for v in values))
        except (TypeError, ValueError):
            raise ModelError(
                f"modal damping ratios must be numbers (one, or one per elastic mode), "
                f"got {ratios!r}"
            ) from None


@serializable
@dataclass(frozen=True)
class RayleighDamping:
    """C = α·M + β·K; alpha [1/s], beta [s]."""

    alpha: float = 0.0
    beta: float = 0.0


Damping = ModalDamping | RayleighDamping


def damping_label(damping: Damping) -> str:
    """Short text of a damping model: '3 % modal damping', 'Rayleigh damping α = …, β = …'."""
    if isinstance(damping, RayleighDamping):
        return f"Rayleigh damping α = {damping.alpha:g} 1/s, β = {damping.beta:g} s"
    if len(damping.ratios) == 1:
        return f"{100.0 * damping.ratios[0]:g} % modal damping"
    return "modal damping ratios per mode"


def damping_ratios(modal: ModalResult, damping: Damping) -> np.ndarray:
    """(m,) damping ratio ζ [-] of each mode of ``modal``; zero on rigid-body modes.

    Modal ratios: one value for every elastic mode, or one per elastic mode in ascending order
    (a longer list is cut to the model's elastic modes, so one list serves a model and its
    reduction). Rayleigh: ζr = α/(2ωr) + β·ωr/2 on elastic modes only: the α·M part would damp
    a rigid-body mode too (C·φ = α·M·φ), which a free driveline does not have, so it is left out.
    """
    omega = modal.omega
    zeta = np.zeros_like(omega)
    elastic = omega > 0.0
    if isinstance(damping, RayleighDamping):
        if not all(np.isfinite(v) and v >= 0.0 for v in (damping.alpha, damping.beta)):
            raise ModelError("Rayleigh alpha [1/s] and beta [s] must be finite and >= 0")
        w = omega[elastic]
        zeta[elastic] = damping.alpha / (2.0 * w) + damping.beta * w / 2.0
        return zeta
    ratios = np.asarray(damping.ratios, dtype=float)
    if ratios.ndim != 1 or ratios.size == 0 or not np.all(np.isfinite(ratios) & (ratios >= 0.0)):
        raise ModelError(f"modal damping ratios must be finite and >= 0, got {damping.ratios}")
    n_elastic = int(elastic.sum())
    if ratios.size == 1:
        zeta[elastic] = ratios[0]
    elif ratios.size >= n_elastic:
        zeta[elastic] = ratios[:n_elastic]
    else:
        raise ModelError(
            f"{ratios.size} modal damping ratios given for {n_elastic} elastic modes; "
            "give one value, or one per elastic mode"
        )
    return zeta


def modal_damping_matrix(modal: ModalResult, zeta: np.ndarray) -> np.ndarray:
    """(n, n) C = M·Φ·diag(2·ζ·ω)·Φᵀ·M [N·m·s/rad] for mass-normalised Φ (all modes kept).

    Φᵀ·C·Φ = diag(2ζω) since Φᵀ·M·Φ = I (Clough & Penzien 1993, ch. 12);
    zeta : (m,) [-], zero on rigid-body modes, whose ω = 0 drops them in any case.
    """
    M, phi = modal.system.M, modal.shapes
    return M @ phi @ np.diag(2.0 * zeta * modal.omega) @ phi.T @ M
