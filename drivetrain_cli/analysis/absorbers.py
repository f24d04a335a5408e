"""Centrifugal pendulum absorbers in the engine-order analyses: order by order, not constant.

A pendulum absorber adds J_eff(n) [kg·m²] (:meth:`PendulumAbsorber.effective_inertia`) to its host
at engine order n. The order response is the base model's receptance H0 with that inertia
attached by the Sherman–Morrison update of the dynamic stiffness D = D0 + Z·s·sᵀ, Z = −ω²·J_eff,
s the host's selector (structural modification by receptance coupling; Ewins, Modal Testing,
2nd ed. 2000, §6.4):

    H = H0 − (H0·s)(sᵀ·H0) / (1/Z + sᵀ·H0·s)

so the base model keeps its own damping, and at the tuned order (Z = ∞, 1/Z = 0) the host's
response sᵀ·H·e is exactly zero. The crossings of order n on the Campbell diagram are the natural
frequencies of K·φ = ω²·M_n·φ, M_n = M + Σ J_eff(n)·s·sᵀ, with a host at its tuned order held
still (φ restricted to sᵀ·φ = 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from ..errors import Arg, Message, ModelError
from ..model.absorbers import PendulumAbsorber
from ..model.system import System
from .damping import Damping
from .frf import frequency_response
from .modal import ModalResult, solve_modes


def _host_row(system: System, absorber: PendulumAbsorber) -> tuple[str, np.ndarray]:
    """The host's name in ``system`` and its selector s; a ModelError if it is not in it."""
    host = system.resolve(absorber.host)
    if host not in system.dofs and host not in system.nodes:
        raise ModelError(
            Message(
                f"pendulum absorber {absorber.name!r}: its host {absorber.host!r} is not in "
                f"{system.name} (a reduction removed it?); keep it, e.g. reduce ",
                Arg("keep"),
                f" {absorber.host}",
            )
        )
    return host, system.selector(host)


def order_receptance(
    modal: ModalResult,
    frequencies_hz: np.ndarray,
    excitation: str,
    damping: Damping,
    absorbers: Sequence[PendulumAbsorber],
    order: float,
) -> np.ndarray:
    """(n, f) receptance θ/T [rad/(N·m)] to a torque at ``excitation`` with the absorbers
    attached at engine ``order`` (module docstring)."""
    system = modal.system
    f = np.asarray(frequencies_hz, dtype=float)
    hosts = [_host_row(system, a)[0] for a in absorbers]
    names = list(dict.fromkeys([excitation, *hosts]))
    cols = {n: frequency_response(modal, f, n, damping).receptance for n in names}
    w2 = (2.0 * np.pi * f) ** 2
    for absorber, host in zip(absorbers, hosts, strict=True):
        j = absorber.effective_inertia(order)
        inv_z = np.zeros_like(w2) if np.isinf(j) else -1.0 / (w2 * j)
        s = system.selector(host)
        at_host = s @ cols[host]
        denominator = inv_z + at_host
        for name in [n for n in names if n != host] + [host]:  # the host's column last
            cols[name] = cols[name] - cols[host] * ((s @ cols[name]) / denominator)
    return cols[excitation]


def order_system(
    system: System, absorbers: Sequence[PendulumAbsorber], order: float
) -> tuple[System | None, np.ndarray, np.ndarray]:
    """The model at engine ``order``: (system with M_n, or None when a host is held still or
    M_n is not positive definite), and K, M_n restricted to the motions the order allows."""
    if not absorbers:
        return system, np.asarray(system.K), np.asarray(system.M)
    M = np.array(_dense(system.M), dtype=float)
    K = np.array(_dense(system.K), dtype=float)
    pinned = []
    for a in absorbers:
        s = _host_row(system, a)[1]
        j = a.effective_inertia(order)
        if np.isinf(j):
            pinned.append(s)
        else:
            M += j * np.outer(s, s)
    if pinned:
        from scipy.linalg import null_space

        Q = null_space(np.array(pinned))
        return None, Q.T @ K @ Q, Q.T @ M @ Q
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        return None, K, M
    return replace(system, M=M), K, M


def order_modes(
    system: System, absorbers: Sequence[PendulumAbsorber], order: float
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Elastic modes at engine ``order``: their indices (rigid-body modes counted first, as in
    :class:`ModalResult`), natural frequencies [Hz] and descriptions."""
    varied, K, M = order_system(system, absorbers, order)
    if varied is not None:
        modal = solve_modes(varied)
        k = np.flatnonzero(modal.omega > 0.0)
        return k, modal.frequencies_hz[k], tuple(modal.descriptions[i] for i in k)
    from scipy.linalg import eig

    lam = eig(K, M, right=False)
    scale = max(float(np.max(np.abs(np.diag(K)) / np.maximum(np.abs(np.diag(M)), 1e-300))), 1.0)
    real = np.isfinite(lam) & (np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (lam.real > 1e-9 * scale)
    hz = np.sort(np.sqrt(lam.real[real])) / (2.0 * np.pi)
    names = ", ".join(a.name for a in absorbers)
    held = any(a.tuned(order) for a in absorbers)
    what = "host held still" if held else "negative effective inertia"
    index = np.arange(hz.size) + system.rigid_modes.shape[1]
    return index, hz, tuple(f"with pendulum {names} at order {order:g} ({what})" for _ in hz)


def _dense(A: object) -> np.ndarray:
    if hasattr(A, "toarray"):
        if A.shape[0] > 2000:  # type: ignore[attr-defined]
            raise ModelError("pendulum absorbers need a model of at most 2000 DOFs")
        return A.toarray()  # type: ignore[attr-defined]
    return np.asarray(A)
