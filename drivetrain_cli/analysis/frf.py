"""Frequency response to a unit harmonic torque T·e^{iωt} at one DOF (paper Eqs 29-32).

Receptance H = θ/T [rad/(N·m)], mobility Y = iω·H = θ̇/T (Eq 31) [rad/s/(N·m)], accelerance
−ω²·H = θ̈/T, and motion transmissibility TR_αj = θ̇α/θ̇j = Hαj/Hjj (Eq 32). All amplitudes are
0-peak. With proportional damping the response is the modal sum
H = Σ φr·φrᵀ / (ωr² − ω² + 2i·ζr·ωr·ω) (Ewins, Modal Testing, 2000, Eq 2.68); with dampers on
couplings it is a batched direct solve of (K − ω²M + iωC)·θ = T.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.assembly import System
from .damping import Damping, ModalDamping, damping_ratios, modal_damping_matrix
from .modal import ModalResult


@dataclass(frozen=True)
class FrequencyResponse:
    """Receptance of every DOF to a unit torque at ``excitation``.

    frequencies_hz : (f,) [Hz]. receptance : (n, f) complex [rad/(N·m)].
    """

    dofs: tuple[str, ...]
    excitation: str
    frequencies_hz: np.ndarray
    receptance: np.ndarray
    method: str

    @property
    def omega(self) -> np.ndarray:
        return 2.0 * np.pi * self.frequencies_hz

    @property
    def mobility(self) -> np.ndarray:
        """θ̇/T [rad/s per N·m], paper Eq 31."""
        return 1j * self.omega * self.receptance

    @property
    def accelerance(self) -> np.ndarray:
        """θ̈/T [rad/s² per N·m]."""
        return -(self.omega**2) * self.receptance

    def transmissibility(self, reference: str | None = None) -> np.ndarray:
        """θ̇α/θ̇ref, paper Eq 32; the reference defaults to the excitation DOF."""
        ref = self.row(reference or self.excitation)
        ratio = self.receptance / self.receptance[ref]
        ratio[ref] = 1.0  # exactly, not x/x in complex arithmetic
        return ratio

    def row(self, dof: str) -> int:
        if dof not in self.dofs:
            raise ModelError(f"no DOF named {dof!r}; known DOFs: {', '.join(self.dofs)}")
        return self.dofs.index(dof)

    def at(self, quantity: np.ndarray, dof: str, frequency_hz: float) -> complex:
        """``quantity`` (one of the (n, f) arrays) at ``dof``, interpolated to ``frequency_hz``."""
        row = quantity[self.row(dof)]
        f = self.frequencies_hz
        return complex(
            np.interp(frequency_hz, f, row.real) + 1j * np.interp(frequency_hz, f, row.imag)
        )


def unit_torque(system: System, name: str) -> np.ndarray:
    """(n,) generalised force [N·m] of a unit torque at DOF or node ``name``.

    A node folded into a DOF by a rigid link gets Tᵀ·e_node (virtual work, Friswell et al. 2010
    §2.4): a gear rigidly meshed to its DOF passes the torque on times its speed ratio.
    """
    if name in system.dofs or name not in system.nodes:
        force = np.zeros(system.size)
        force[system.index(name)] = 1.0
        return force
    return system.T[system.nodes.index(name)].copy()


def frequency_grid(fmin: float, fmax: float, points: int, log: bool = False) -> np.ndarray:
    """Frequencies [Hz], linear or logarithmic, endpoints included."""
    if not (0.0 < fmin < fmax) or points < 2:
        raise ModelError(f"need 0 < fmin < fmax and points >= 2, got {fmin}, {fmax}, {points}")
    return np.geomspace(fmin, fmax, points) if log else np.linspace(fmin, fmax, points)


def frequency_response(
    modal: ModalResult,
    frequencies_hz: np.ndarray,
    excitation: str,
    damping: Damping | None = None,
) -> FrequencyResponse:
    """Receptance of all DOFs to a unit torque at ``excitation`` over ``frequencies_hz``.

    ``modal`` must hold all modes of its system; ``damping`` defaults to 5 % modal (Eq 29).
    """
    damping = damping or ModalDamping()
    system = modal.system
    if modal.shapes.shape[1] != system.size:
        raise ModelError("the FRF needs every mode of the system; solve without n_modes")
    j = system.index(excitation)
    force = unit_torque(system, excitation)
    w = 2.0 * np.pi * np.asarray(frequencies_hz, dtype=float)
    zeta = damping_ratios(modal, damping)
    if not system.has_dampers:
        wr = modal.omega
        denominator = wr[:, None] ** 2 - w[None, :] ** 2 + 2j * (zeta * wr)[:, None] * w[None, :]
        H = modal.shapes @ ((modal.shapes.T @ force)[:, None] / denominator)
        method = "modal superposition"
    else:
        C = system.C + modal_damping_matrix(modal, zeta)
        Z = (
            system.K[None, :, :]
            - (w**2)[:, None, None] * system.M[None, :, :]
            + 1j * w[:, None, None] * C[None, :, :]
        )
        rhs = np.zeros((w.size, system.size, 1), dtype=complex)
        rhs[:, :, 0] = force
        H = np.linalg.solve(Z, rhs)[:, :, 0].T
        method = "direct solve"
    return FrequencyResponse(system.dofs, system.dofs[j], np.asarray(frequencies_hz), H, method)
