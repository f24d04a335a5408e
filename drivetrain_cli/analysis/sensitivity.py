"""Eigenvalue sensitivities to every stiffness and inertia (Fox & Kapoor, AIAA J. 6(12), 1968).

For K·φ = λ·M·φ with a distinct eigenvalue λ = ω² [rad²/s²] and φ mass-normalised (φᵀ·M·φ = 1),

    ∂λ/∂p = φᵀ·(∂K/∂p − λ·∂M/∂p)·φ,

and with λ = (2π·f)², ∂f/∂p = ∂λ/∂p / (8π²·f) [Hz per unit of p]. The normalised elasticity
(p/f)·∂f/∂p = (p/(2λ))·∂λ/∂p [-] says by how many percent f moves for 1 % of p. A spring k·d·dᵀ
has ∂K/∂k = d·dᵀ; a node inertia J has ∂M/∂J = tᵀ·t with t its row of the constraint matrix T
(M = Tᵀ·diag(J)·T). Since f is homogeneous of degree ½ in the stiffnesses and −½ in the
inertias, the elasticities of each mode sum to +½ over all springs and −½ over all inertias
(Euler's theorem), a check the tests make. Repeated eigenvalues need the subspace form of the
derivative and are not handled.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..model.system import System
from .modal import ModalResult


@dataclass(frozen=True)
class ElementParameter:
    """A stiffness or inertia of a system: name, kind ('stiffness' or 'inertia'), SI value, and
    its derivative matrices ∂M/∂p, ∂K/∂p (n, n)."""

    name: str
    kind: str
    value: float
    dM: np.ndarray
    dK: np.ndarray


def element_parameters(system: System, inertias: Mapping[str, float]) -> list[ElementParameter]:
    """Every spring of ``system`` and every node inertia in ``inertias`` (node -> J [kg·m²]; a
    node must be a row of ``system.T``); zero inertias are left out."""
    n = system.size
    zero = np.zeros((n, n))
    out = [
        ElementParameter(
            f"{s.name} ({s.group})" if s.group != s.name else s.name,
            "stiffness",
            s.stiffness,
            zero,
            np.outer(s.deflection, s.deflection),
        )
        for s in system.springs
    ]
    for node, J in inertias.items():
        if J > 0.0:
            t = system.T[system.nodes.index(node)]
            out.append(ElementParameter(node, "inertia", J, np.outer(t, t), zero))
    return out


def eigenvalue_derivatives(
    modal: ModalResult, dM: np.ndarray, dK: np.ndarray, modes: np.ndarray | None = None
) -> np.ndarray:
    """(P, m) ∂λ/∂p = φᵀ·(∂K/∂p − λ·∂M/∂p)·φ for stacked dM, dK (P, n, n) and ``modes``."""
    k = np.arange(modal.n_rigid, modal.omega.size) if modes is None else np.asarray(modes)
    phi = modal.shapes[:, k]
    lam = modal.omega[k] ** 2
    dk = np.einsum("im,pij,jm->pm", phi, dK, phi)
    dm = np.einsum("im,pij,jm->pm", phi, dM, phi)
    return dk - lam[None, :] * dm


@dataclass(frozen=True)
class Sensitivity:
    """Sensitivities of the elastic modes of one system.

    parameters : the varied elements. modes : indices into the modal result. frequencies_hz :
    (m,) [Hz]. dlambda : (P, m) ∂λ/∂p [rad²/s² per unit]. descriptions : (m,) display text.
    """

    parameters: tuple[ElementParameter, ...]
    modes: np.ndarray
    frequencies_hz: np.ndarray
    dlambda: np.ndarray
    descriptions: tuple[str, ...]

    @property
    def dfreq(self) -> np.ndarray:
        """(P, m) ∂f/∂p [Hz per unit of p]."""
        return self.dlambda / (8.0 * np.pi**2 * self.frequencies_hz[None, :])

    @property
    def elasticity(self) -> np.ndarray:
        """(P, m) (p/f)·∂f/∂p [-]."""
        values = np.array([p.value for p in self.parameters])
        return values[:, None] * self.dfreq / self.frequencies_hz[None, :]


def sensitivities(modal: ModalResult, inertias: Mapping[str, float]) -> Sensitivity:
    """∂λ/∂p of every elastic mode of ``modal`` to every spring and node inertia."""
    params = element_parameters(modal.system, inertias)
    modes = np.arange(modal.n_rigid, modal.omega.size)
    dM = np.stack([p.dM for p in params])
    dK = np.stack([p.dK for p in params])
    dlam = eigenvalue_derivatives(modal, dM, dK, modes)
    return Sensitivity(
        tuple(params),
        modes,
        modal.frequencies_hz[modes],
        dlam,
        tuple(modal.descriptions[k] for k in modes),
    )
