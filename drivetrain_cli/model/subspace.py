"""A canonical basis of a subspace: the same vectors whatever basis a solver returned.

Rigid-body motions of a power split (two per part) and the modes of a repeated natural frequency
(the planet modes of N equally spaced planets, multiplicity N − 1) span subspaces in which any
M-orthonormal basis is as good as another; an eigensolver or an SVD returns one that depends on
the DOF order. This one depends only on the subspace, M and a DOF ranking (largest inertia first,
then name): Gram-Schmidt in the M inner product of the M-orthogonal projections of the unit vectors
e_i onto the subspace, in ranking order (Golub & Van Loan, Matrix Computations, 4th ed., 2013,
§5.2.7, and §8.7 for the M inner product of K·x = λ·M·x).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def ranking(mass: np.ndarray, names: Sequence[str]) -> list[int]:
    """DOF positions by inertia M_ii [kg·m²], largest first, then by name."""
    diagonal = mass if mass.ndim == 1 else np.diagonal(mass)
    return sorted(range(len(names)), key=lambda i: (-float(diagonal[i]), names[i]))


def canonical_basis(basis: np.ndarray, mass: np.ndarray, order: Sequence[int]) -> np.ndarray:
    """(n, r) M-orthonormal basis of span(``basis``) (n, r) fixed by the subspace, ``mass``
    ((n,) diagonal of M, or M (n, n)) and the DOF ``order`` (:func:`ranking`)."""

    def times_m(x: np.ndarray) -> np.ndarray:
        return mass.reshape((-1,) + (1,) * (x.ndim - 1)) * x if mass.ndim == 1 else mass @ x

    r = basis.shape[1]
    mb = times_m(basis)
    gram = basis.T @ mb
    diagonal = mass if mass.ndim == 1 else np.diagonal(mass)
    out: list[np.ndarray] = []
    for i in order:
        if len(out) == r:
            break
        v = basis @ np.linalg.solve(gram, mb[i])  # M-projection of e_i onto the subspace
        for u in out:
            v = v - u * (u @ times_m(v))
        norm = float(np.sqrt(max(v @ times_m(v), 0.0)))
        if norm > 1e-6 * np.sqrt(diagonal[i]):
            out.append(v / norm)
    return np.array(out).T if len(out) == r else basis
