"""Eigenpairs of K·x = λ·M·x for :func:`~drivetrain_cli.analysis.modal.solve_modes`.

Small models: the symmetric standard problem A = M^(-1/2)·K·M^(-1/2) (a diagonal M; the
Cholesky factor M = L·Lᵀ otherwise, as the consistent mass of a distributed shaft gives) solved
in full by LAPACK through numpy, so start-up stays free of scipy.
Large models asking for a few modes: Lanczos in shift-invert mode on the sparse K, M
(scipy.sparse.linalg.eigsh, ARPACK; Ericsson & Ruhe, Math. Comp. 35, 1980), which factorises
K − σ·M once and finds the eigenvalues nearest σ. With σ < 0 below the semi-definite K's
spectrum, the nearest are the lowest, rigid-body modes first.
"""

from __future__ import annotations

import numpy as np

from ..model.matrices import sparse_matrices
from ..model.system import System
from .blas import blas_threads

SPARSE_ABOVE = 400
"""Models with more DOFs than this solve only the modes asked for, when that is under a quarter."""


def eigenpairs(system: System, n_modes: int | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """(λ (k,) ascending [rad²/s²], X (n, k) with Xᵀ·M·X = I, λ_max or an upper bound of it).

    k = n, or about ``n_modes`` on the sparse path (never fewer than ``n_modes``).
    """
    n = system.size
    if n_modes is not None and n > SPARSE_ABOVE and n_modes < n // 4:
        floor = _mass_floor(system)
        if floor > 0.0:
            return _lowest(system, n_modes, floor)
    with blas_threads(n):
        return _dense(system)


def _dense(system: System) -> tuple[np.ndarray, np.ndarray, float]:
    """Every eigenpair, by LAPACK's symmetric solver on the standard form."""
    if system.diagonal_mass:
        s = 1.0 / np.sqrt(np.diagonal(system.M))
        A = system.K * s[:, None] * s[None, :]
        A = 0.5 * (A + A.T)
        lam, Y = np.linalg.eigh(A)
        X = s[:, None] * Y
    else:  # the consistent mass of distributed shafts: M = L·Lᵀ, A = L⁻¹·K·L⁻ᵀ
        M = system.M.toarray() if hasattr(system.M, "toarray") else system.M
        K = system.K.toarray() if hasattr(system.K, "toarray") else system.K
        Linv = np.linalg.inv(np.linalg.cholesky(M))
        A = Linv @ K @ Linv.T
        A = 0.5 * (A + A.T)
        lam, Y = np.linalg.eigh(A)
        X = Linv.T @ Y
    return lam, X, max(abs(float(lam[-1])), np.finfo(float).tiny)


def _mass_floor(system: System) -> float:
    """Lower bound of λ_min(D^(-1/2)·M·D^(-1/2)) [-], D = diag(M): 1 for a diagonal M, else
    1 − max_i Σ_(j≠i) |M_ij|/√(m_i·m_j) by Gershgorin's theorem (≤ 0: no bound)."""
    if system.diagonal_mass:
        return 1.0
    import scipy.sparse as sp

    M = sp.coo_matrix(system.M)
    m = M.diagonal()
    off = M.row != M.col
    rows = np.zeros(system.size)
    np.add.at(rows, M.row[off], np.abs(M.data[off]) / np.sqrt(m[M.row[off]] * m[M.col[off]]))
    return float(1.0 - rows.max())


def _lowest(system: System, k: int, floor: float = 1.0) -> tuple[np.ndarray, np.ndarray, float]:
    """The ``k`` lowest eigenpairs by shift-invert Lanczos; λ_max bounded by Gershgorin.

    Gershgorin's theorem on D^(-1/2)·K·D^(-1/2) with D = diag(M):
    λ_max ≤ max_i Σ_j |K_ij|/√(m_i·m_j), divided by ``floor`` ≤ λ_min(D^(-1/2)·M·D^(-1/2))
    when M is not diagonal (:func:`_mass_floor`; λ(K, M) ≤ λ_max(K̂)/λ_min(M̂) by the
    Courant-Fischer theorem).
    σ = −10⁻⁸·that bound keeps K − σ·M positive definite and the lowest modes well separated
    after inversion. The start vector is fixed, so a run repeats bit for bit.
    """
    from scipy.sparse.linalg import eigsh

    K, M = sparse_matrices(system)
    m = M.diagonal()
    s = 1.0 / np.sqrt(m)
    Kabs = abs(K).tocoo()
    rows = np.zeros(system.size)
    np.add.at(rows, Kabs.row, Kabs.data * s[Kabs.row] * s[Kabs.col])
    bound = max(float(rows.max()) / floor, np.finfo(float).tiny)
    v0 = np.linspace(1.0, 2.0, system.size)
    lam, X = eigsh(K, k=k, M=M, sigma=-1e-8 * bound, which="LM", v0=v0)
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    X = X / np.sqrt(np.einsum("ij,ij->j", X, system.mass_times(X)))
    return lam, X, bound
