"""Rigid-body kinematics of an assembled model: its connected parts, their mass-normalised
rigid-body modes and free motions, from the springs' deflection vectors alone."""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from itertools import pairwise

import numpy as np

from .spring import Spring
from .subspace import canonical_basis, ranking


def rigid_kinematics(
    springs: Sequence[Spring], n: int, mass: np.ndarray, names: Sequence[str] | None = None
) -> tuple[tuple[tuple[int, ...], ...], np.ndarray, np.ndarray]:
    """Connected parts of the DOF graph, their mass-normalised rigid-body modes, and each
    part's free motion (its rigid motion with the springs to ground released: the speed ratios).

    A rigid-body mode leaves every spring undeflected, d·φ = 0 (Friswell et al. 2010, §2.4).
    For a spring on two DOFs, vi·φi + vj·φj = 0 fixes the speed ratio φj/φi = −vi/vj, so a
    part whose springs all join two DOFs at consistent ratios has one mode in closed form, found
    by a walk over its springs; a spring on one DOF (to ground) then holds the whole part, which
    has no rigid-body mode. A part with a spring on more than two DOFs (a condensed model), or
    with ratios that disagree around a loop, gets the null space of its deflection vectors from
    an SVD. Modes are scaled to φᵀ·M·φ = 1 [1/√(kg·m²)] with the largest entry
    positive. ``mass`` is M's diagonal (n,) when M is diagonal, else M (n, n). A part with
    several rigid-body motions (a power split) gets the canonical M-orthonormal basis of
    :func:`~drivetrain_cli.model.subspace.canonical_basis`, ranked by inertia and ``names``.
    """
    neighbours: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    special = np.zeros(n, dtype=bool)  # DOFs of springs the closed form does not cover
    grounded = np.zeros(n, dtype=bool)  # DOFs held by a spring on one DOF (to ground)
    for s in springs:
        idx = s.index
        if idx.size == 2:
            i, j = int(idx[0]), int(idx[1])
            vi, vj = s.values.tolist()
            neighbours[i].append((j, -vi / vj))
            neighbours[j].append((i, -vj / vi))
        elif idx.size == 1:
            grounded[idx] = True
        elif idx.size:
            special[idx] = True
            for i, j in pairwise(idx.tolist()):
                neighbours[i].append((j, np.nan))
                neighbours[j].append((i, np.nan))
    nan = float("nan")
    ratio: list[float] = [nan] * n  # plain floats: the walk is scalar work
    seen = [False] * n
    parts: list[tuple[int, ...]] = []
    found: list[bool] = []  # whether each part's walk found consistent ratios
    modes: list[np.ndarray] = []
    free: list[np.ndarray] = []
    for start in range(n):
        if seen[start]:
            continue
        seen[start], ratio[start] = True, 1.0
        part, queue, clean = [start], deque([start]), True
        while queue:
            i = queue.popleft()
            for j, r in neighbours[i]:
                value = ratio[i] * r
                if not seen[j]:
                    seen[j] = True
                    ratio[j] = 1.0 if value != value else value
                    part.append(j)
                    queue.append(j)
                elif not abs(ratio[j] - value) <= 1e-12 * abs(ratio[j]):
                    clean = False  # NaN too; the SVD decides (with its own rank tolerance)
        parts.append(tuple(sorted(part)))
        found.append(clean)
    values = np.array(ratio)
    for part, clean in zip(parts, found, strict=True):
        index = np.array(part)
        if clean and not special[index].any():
            motion = np.zeros(n)
            motion[index] = values[index]
            if grounded[index].any():
                free.append(motion)
                continue  # v·φ_i = 0 at a grounded DOF, and the fixed ratios carry φ = 0 over
            local = values[index][:, None]
        else:
            local = _null_space(springs, index)
        if local.shape[1] > 1:
            part_mass = mass[index] if mass.ndim == 1 else mass[np.ix_(index, index)]
            labels = [names[i] for i in index] if names is not None else [str(i) for i in index]
            local = canonical_basis(local, part_mass, ranking(part_mass, labels))
        for column in local.T:
            mode = np.zeros(n)
            mode[index] = column
            if mass.ndim == 1:
                norm = float(np.sum(mass[index] * column * column))
            else:
                norm = float(column @ mass[np.ix_(index, index)] @ column)
            mode /= np.sqrt(norm)
            modes.append(mode * np.sign(mode[np.abs(mode).argmax()]))
            free.append(modes[-1])
    rigid = np.array(modes).T if modes else np.zeros((n, 0))
    return tuple(parts), rigid, np.array(free).T if free else np.zeros((n, 0))


def _null_space(springs: Sequence[Spring], index: np.ndarray) -> np.ndarray:
    """(len(index), r) basis of {x : d[index]·x = 0 for every spring touching ``index``}."""
    position = {int(i): k for k, i in enumerate(index)}
    rows = []
    for s in springs:
        if s.index.size and int(s.index[0]) in position:
            row = np.zeros(index.size)
            row[[position[int(i)] for i in s.index]] = s.values
            rows.append(row)
    if not rows:
        return np.ones((index.size, 1))
    _, sv, vt = np.linalg.svd(np.array(rows))
    rank = int(np.sum(sv > sv.max() * index.size * 1e-12))
    return vt[rank:].T
