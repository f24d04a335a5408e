"""Dense-or-sparse matrix building for assembly: Σ v at (i, j), Σ k·d·dᵀ, and (K, M) as CSC.

Models up to :data:`DENSE_LIMIT` DOFs hold dense arrays, larger ones scipy.sparse CSR arrays;
scipy.sparse is imported only on those paths.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelError

if TYPE_CHECKING:
    from .system import System

DENSE_LIMIT = 2000
"""Models up to this many DOFs hold dense M, K, C, T; larger ones scipy.sparse CSR matrices
(a dense 10,000-DOF matrix is 800 MB that the kernel must zero before use)."""

EMPTY_I = np.zeros(0, dtype=int)
EMPTY_F = np.zeros(0)


def require_inertia(dofs: Sequence[str], masses: Sequence[float]) -> None:
    """Refuse a DOF whose diagonal mass ``masses[i]`` [kg·m²] is not positive: M is singular."""
    for name, m in zip(dofs, masses, strict=True):
        if not m > 0.0:
            raise ModelError(
                f"DOF {name!r} has zero inertia, so the mass matrix is singular; give it an "
                "inertia or weld it to a neighbour",
                dof=name,
                field="inertia",
                reason="zero_inertia",
            )


def scatter(n: int, entries: np.ndarray, coefficient: np.ndarray) -> np.ndarray:
    """(n, n) Σ coefficient·d·dᵀ from each spring's (ca, cb, va, vb), added in spring order.

    Each term is (vi·vj)·k as in k·outer(d, d), so the sums equal a dense accumulation bit for bit.
    """
    if not len(entries):
        return sum_matrix(n, n, EMPTY_I, EMPTY_I, EMPTY_F)
    ca, cb = entries[:, 0].astype(int), entries[:, 1].astype(int)
    va, vb = entries[:, 2], entries[:, 3]
    rows = np.array([ca, ca, cb, cb]).T.ravel()  # spring by spring: (a, a), (a, b), (b, a), (b, b)
    cols = np.array([ca, cb, ca, cb]).T.ravel()
    terms = (np.array([va * va, va * vb, vb * va, vb * vb]) * coefficient).T.ravel()
    return sum_matrix(n, n, rows, cols, terms)


def sum_matrix(rows: int, cols: int, i: np.ndarray, j: np.ndarray, v: np.ndarray) -> object:
    """(rows, cols) Σ v at (i, j), duplicates added in the order given: a dense array, or a
    scipy.sparse CSR array beyond :data:`DENSE_LIMIT` (scipy imported only then)."""
    if max(rows, cols) > DENSE_LIMIT:
        import scipy.sparse as sp

        return sp.csr_array((v, (i, j)), shape=(rows, cols))
    A = np.zeros((rows, cols))
    if len(v):
        np.add.at(A.ravel(), i * cols + j, v)
    return A


def diagonal_of(A: object) -> np.ndarray:
    """The diagonal of a dense or scipy.sparse matrix, (n,)."""
    return A.diagonal() if hasattr(A, "tocsr") else np.diagonal(A)  # type: ignore[union-attr]


def sparse_matrices(system: System) -> tuple[object, object]:
    """(K, M) of ``system`` as scipy CSC matrices, K built from the springs in O(springs + n).

    scipy.sparse is imported here only, for the large-model paths.
    """
    import scipy.sparse as sp

    if hasattr(system.K, "tocsc"):
        return system.K.tocsc(), system.M.tocsc()  # type: ignore[attr-defined]
    rows, cols, vals = [], [], []
    for s in system.springs:
        i, v = s.index, s.values
        rows.append(np.repeat(i, i.size))
        cols.append(np.tile(i, i.size))
        vals.append(np.outer(v, v).ravel() * s.stiffness)
    n = system.size
    if rows:
        K = sp.coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
        ).tocsc()
    else:
        K = sp.csc_matrix((n, n))
    M = sp.diags(np.diag(system.M)).tocsc() if system.diagonal_mass else sp.csc_matrix(system.M)
    return K, M
