"""The harmonic balance condensed to the nonlinear rows: unknowns x = D·q per harmonic.

With a reference stiffness κ_j [N/m or N·m/rad] and damper γ_j along each nonlinear row d_j,
the linear part K_r = K + Dᵀ·diag(κ)·D, C_r = C + Dᵀ·diag(γ)·D carries the tangent of every law
in contact (so that no harmonic meets an undamped resonance of a wheel in free flight), and the
laws act as f̃ = f − κ·x − γ·ẋ. Per harmonic h of the base ω [rad/s], in complex form
q_h = c_h − i·s_h, the full balance (:mod:`.system`) is Z_h·q_h + Dᵀ·f̃_h = F_h with the
dynamic stiffness

    Z_h = K_r − (hω)²·M + i·hω·C_r   (Z_0 with the pin of the rigid-body modes, :mod:`.system`),

so q_h = W_h·(F_h − Dᵀ·f̃_h), W_h = Z_h⁻¹ the receptance, and the unknowns x_h = D·q_h solve

    r_h(x) = x_h − D·W_h·(F_h − Dᵀ·f̃_h(x)) = 0,

k·(2H + 1) equations for k nonlinear rows instead of n·(2H + 1) (the dynamic condensation of
the linear DOFs, exact at every ω: Krack & Gross, Harmonic Balance for Nonlinear Vibration
Problems, 2019, §4.1; NLvib's condensation to the nonlinear DOFs). Every DOF's coefficients are
recovered from the same line. The Jacobian is I + G·∂f̃/∂x with G_h = D·W_h·Dᵀ block-diagonal
in the harmonics and ∂f̃/∂x block-diagonal in the elements (AFT, Krack & Gross Eq 3.26).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .system import HBSystem


def to_complex(A: np.ndarray) -> np.ndarray:
    """(H + 1, ...) complex a_h = c_h − i·s_h of real coefficients A (2H + 1, ...)."""
    return np.concatenate([A[:1].astype(complex), A[1::2] - 1j * A[2::2]])


def to_real(Z: np.ndarray) -> np.ndarray:
    """(2H + 1, ...) real coefficients of complex ones Z (H + 1, ...) (:func:`to_complex`)."""
    out = np.empty((2 * Z.shape[0] - 1, *Z.shape[1:]))
    out[0] = Z[0].real
    out[1::2], out[2::2] = Z[1:].real, -Z[1:].imag
    return out


@dataclass(frozen=True)
class Condensed:
    """The harmonic balance of ``system`` on its k nonlinear rows (module docstring).

    kappa, gamma : (k,) the reference stiffness and damper of each row (:meth:`of`).
    """

    system: HBSystem
    kappa: np.ndarray
    gamma: np.ndarray
    unit = "rad/s"  # the parameter of its continuation: the base frequency ω

    @classmethod
    def of(cls, system: HBSystem) -> Condensed:
        """A backlash mesh's contact stiffness and damper, a staged spring's stiffest stage."""
        staged = [max(float(np.max(c.stiffness)), 1e-300) for c in system.staged.curves]
        kappa = np.concatenate([system.backlash.stiffness, staged])
        gamma = np.concatenate([system.backlash.damping, np.zeros(len(staged))])
        return cls(system, kappa, gamma)

    @property
    def k(self) -> int:
        return self.system.D.shape[0]

    @property
    def size(self) -> int:
        return self.system.basis.m * self.k

    @cached_property
    def _linear(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """K_r, C_r and the pin of the 0th harmonic (n, n) [N·m/rad, N·m·s/rad, N·m/rad]."""
        s = self.system
        Kr = s.K + s.D.T @ (self.kappa[:, None] * s.D)
        return Kr, s.C + s.D.T @ (self.gamma[:, None] * s.D), s._pin()

    def receptances(self, w: float) -> np.ndarray:
        """W_h (H + 1, n, n) [rad/(N·m)] at base ω [rad/s]."""
        s, (Kr, Cr, pin) = self.system, self._linear
        h = np.arange(s.basis.H + 1)[:, None, None]
        Z = Kr - (h * w) ** 2 * s.M + 1j * h * w * Cr
        Z[0] += pin
        return np.linalg.inv(Z)

    def forces(self, X: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """f̃ = f − κ·x − γ·ẋ as coefficients (m, k), ∂f̃/∂X (k, m, m) and ∂f̃/∂ω (m, k) at
        X (m, k) (:meth:`.system.HBSystem.forces`; the reference part exactly, in the
        coefficients)."""
        basis = self.system.basis
        fn, J, dfn = self.system.forces(X, w)
        dX = basis.Dt @ X
        fn = fn - self.kappa * X - w * self.gamma * dX
        J = (
            J
            - self.kappa[:, None, None] * np.eye(basis.m)
            - (w * self.gamma)[:, None, None] * basis.Dt
        )
        return fn, J, dfn - self.gamma * dX

    def residual(self, X: np.ndarray, w: float) -> np.ndarray:
        """r (m, k) [m or rad] at row coefficients X (m, k) (module docstring)."""
        P = self._rows(self.receptances(w))
        return X - to_real(np.einsum("hjn,hn->hj", P, self._load(X, w)))

    def _rows(self, W: np.ndarray) -> np.ndarray:
        """D·W_h (H + 1, k, n)."""
        return np.einsum("jn,hnp->hjp", self.system.D, W)

    def _load(self, X: np.ndarray, w: float) -> np.ndarray:
        """F_h − Dᵀ·f̃_h (H + 1, n) complex [N·m]."""
        fn, _, _ = self.forces(X, w)
        return to_complex(self.system.forcing(w) - fn @ self.system.D)

    def recover(self, X: np.ndarray, w: float) -> np.ndarray:
        """Q (m, n) [rad]: every DOF's coefficients of the solution X (m, k)."""
        return to_real(np.einsum("hnp,hp->hn", self.receptances(w), self._load(X, w)))

    def scale(self, w: float) -> np.ndarray:
        """(k,) a length of each row [m or rad]: the larger of its half clearance and its
        linear response's largest coefficient, which the Newton tolerances are relative to."""
        s = self.system
        W = self.receptances(w)
        x = np.abs(np.einsum("hjn,hn->hj", self._rows(W), to_complex(s.forcing(w)))).max(axis=0)
        half = np.concatenate([s.backlash.half, np.zeros(s.D_s.shape[0])])
        return np.maximum(np.maximum(x, half), 1e-300)

    def jacobian(self, X: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r (m·k,), ∂r/∂X (m·k, m·k) and ∂r/∂ω (m·k,), X flattened harmonic-major.

        ∂r_h/∂ω = D·W_h·(Z_h'·q_h − F_h') + G_h·∂f̃_h/∂ω with Z_h' = −2h²ω·M + i·h·C_r
        (from ∂W/∂ω = −W·Z'·W), F' by a central difference of the forcing alone.
        """
        s, basis = self.system, self.system.basis
        m, k, H = basis.m, self.k, basis.H
        W = self.receptances(w)
        P = self._rows(W)  # (H + 1, k, n)
        G = P @ s.D.T  # (H + 1, k, k)
        fn, Gnl, dfn = self.forces(X, w)
        load = to_complex(s.forcing(w) - fn @ s.D)
        r = X - to_real(np.einsum("hjn,hn->hj", P, load))
        # G in real form: row a of harmonic h takes (c_h, s_h) of f̃ with weights Bc, Bs
        Bc, Bs = np.zeros((m, k, k)), np.zeros((m, k, k))
        Bc[0] = G[0].real
        Bc[1::2], Bs[1::2] = G[1:].real, G[1:].imag
        Bc[2::2], Bs[2::2] = -G[1:].imag, G[1:].real
        pc = np.r_[0, np.repeat(np.arange(1, m, 2), 2)]
        GT = Gnl.transpose(1, 0, 2)  # (m, k, m): [a', j, b]
        J = np.einsum("aij,ajb->aibj", Bc, GT[pc]) + np.einsum("aij,ajb->aibj", Bs, GT[pc + 1])
        J = J.reshape(m * k, m * k) + np.eye(m * k)
        # ∂r/∂ω
        h = np.arange(H + 1)[:, None, None]
        dZ = -2.0 * h**2 * w * s.M + 1j * h * self._linear[1]
        q = np.einsum("hnp,hp->hn", W, load)
        dw = 1e-7 * max(w, 1e-12)
        dF = to_complex((s.forcing(w + dw) - s.forcing(w - dw)) / (2.0 * dw))
        dfn = to_complex(dfn)
        rw = np.einsum("hjn,hn->hj", P, np.einsum("hnp,hp->hn", dZ, q) - dF)
        rw += np.einsum("hij,hj->hi", G, dfn)
        return r.ravel(), J, to_real(rw).ravel()
