"""Many variants of one model as one batched eigenproblem (stacked matrices, bounded chunks).

A varied parameter p enters the assembled (or reduced) system through its effect on M and K.
For the elements the assembly builds directly this effect is affine (paper Eq 1; Friswell et
al., Dynamics of Rotating Machines, 2010, §2.4):

* a spring of stiffness k and deflection vector d adds k·d·dᵀ to K, so ∂K/∂k = d·dᵀ;
* a node inertia J enters M = Tᵀ·diag(J)·T through the constraint matrix T, so ∂M/∂J = tᵀ·t
  with t the node's row of T (a diagonal term for a node that is its own DOF).

Then M(p) = M₀ + Σ Δp_j·∂M/∂p_j and K(p) = K₀ + Σ Δp_j·∂K/∂p_j for every variant, and the
eigenproblems K·φ = λ·M·φ are solved stacked: with M fixed, one Cholesky factor M = L·Lᵀ turns
them into the standard problems A = L⁻¹·K·L⁻ᵀ = A₀ + Σ Δp_j·L⁻¹·∂K/∂p_j·L⁻ᵀ
(Golub & Van Loan, Matrix Computations, 4th ed., §8.7), solved by ``numpy.linalg.eigvalsh``
(frequencies) or ``eigh`` (shapes, for tracking) on the whole chunk at once. A parameter whose
effect is not affine (a radius, which changes d and T; a spring that a reduction puts in series
with another, k₁·k₂/(k₁ + k₂)) rebuilds the matrices per variant and says so; the eigenproblems
stay batched.

Modes are tracked across variants by the modal assurance criterion with the previous variant
(Allemang & Brown 1982), not by index, so a branch keeps its shape where frequencies cross or
veer. Between neighbouring variants the MAC is taken of the eigenvectors Y = Lᵀ·φ of the standard
problem, whose columns are orthonormal: |Yaᵀ·Yb|² = |φaᵀ·M·φb|², the mass-weighted MAC
(Allemang, Sound & Vibration 37(8), 2003), which needs no norms and, for a fixed M, is 1 exactly
for the same mode and 0 for two different ones.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from ..errors import ModelError
from ..model.system import System
from .mac import pair_modes
from .progress import advance

Builder = Callable[[Mapping[str, float]], System]
"""Parameter values (SI) -> the system of that variant; names not given keep their base value."""

AFFINE_RTOL = 1e-9  # a third build must agree with the affine prediction to this, relative
CHUNK_ENTRIES = 2**21  # matrix entries per stacked array: chunk = CHUNK_ENTRIES // n² variants


@dataclass(frozen=True)
class Parameter:
    """One varied parameter and its effect on the system's matrices.

    name : the caller's name for it (a config path). base : its value in the base system (SI).
    dM, dK : (n, n) ∂M/∂p [kg·m²/unit] and ∂K/∂p [N·m/rad/unit] when M and K are affine in p,
    None when the system is rebuilt per variant. how : 'spring' (k·d·dᵀ from the system's
    springs), 'inertia' (through T), 'affine' (both, or a reduced model's linear lumping), or
    'rebuild'. note : why it is rebuilt, for the user.
    """

    name: str
    base: float
    dM: np.ndarray | None
    dK: np.ndarray | None
    how: str
    note: str = ""

    @property
    def affine(self) -> bool:
        return self.how != "rebuild"


def _same_topology(a: System, b: System) -> bool:
    return (
        a.dofs == b.dofs
        and len(a.springs) == len(b.springs)
        and all(
            s.name == t.name and np.array_equal(s.deflection, t.deflection)
            for s, t in zip(a.springs, b.springs, strict=True)
        )
    )


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    scale = max(float(np.abs(a).max()), float(np.abs(b).max()), np.finfo(float).tiny)
    return float(np.abs(a - b).max()) <= AFFINE_RTOL * scale


def linearise(
    build: Builder, base: System, name: str, p0: float, probes: Sequence[float]
) -> Parameter:
    """The effect of parameter ``name`` (base value ``p0``) on M and K of ``base``.

    ``probes`` : two values other than ``p0`` at which the system is built to find and verify the
    effect (the ends of a sweep). Raises ModelError if the parameter changes neither M nor K.
    """
    p1, p2 = (float(v) for v in probes)
    if len({p0, p1, p2}) < 3:
        raise ModelError(
            f"{name}: the probes {p1:g}, {p2:g} must differ from each other and {p0:g}"
        )
    s1, s2 = build({name: p1}), build({name: p2})
    if not (_same_topology(base, s1) and _same_topology(base, s2)):
        return Parameter(
            name, p0, None, None, "rebuild", "changes the DOFs or the geometry of the springs"
        )
    dM = (s1.M - base.M) / (p1 - p0)
    dK = (s1.K - base.K) / (p1 - p0)
    if not (np.any(dM) or np.any(dK)):
        raise ModelError(f"{name} does not change the model's inertia or stiffness matrices")
    changed = [
        i
        for i, (s, t) in enumerate(zip(base.springs, s1.springs, strict=True))
        if s.stiffness != t.stiffness
    ]
    direct = (
        not np.any(dM)
        and changed
        and all(
            np.isclose(base.springs[i].stiffness, p0, rtol=1e-12)
            and np.isclose(s1.springs[i].stiffness, p1, rtol=1e-12)
            and np.isclose(s2.springs[i].stiffness, p2, rtol=1e-12)
            for i in changed
        )
    )
    if direct:  # K = K₀ + (p − p₀)·Σ d·dᵀ over the springs the parameter sets
        dK = sum(np.outer(base.springs[i].deflection, base.springs[i].deflection) for i in changed)
        how = "spring"
    else:
        how = "inertia" if not np.any(dK) else "affine"
    if not (_close(s2.M, base.M + (p2 - p0) * dM) and _close(s2.K, base.K + (p2 - p0) * dK)):
        return Parameter(
            name, p0, None, None, "rebuild", "M or K is not affine in it (rebuilt per variant)"
        )
    return Parameter(name, p0, dM, dK, how)


@dataclass(frozen=True)
class VariantModes:
    """Natural frequencies of many variants of one model.

    values : (N, P) parameter values of each variant (SI). frequencies_hz : (N, m) natural
    frequencies [Hz]; with ``tracked`` column j follows by MAC the mode that is j-th in the first
    variant, otherwise each row is ascending. n_rigid : rigid-body modes (exactly 0 Hz, first).
    rebuilt : names of the parameters whose variants were rebuilt one by one.
    """

    values: np.ndarray
    frequencies_hz: np.ndarray
    tracked: bool
    n_rigid: int
    rebuilt: tuple[str, ...]


def _chunk_size(n: int, chunk: int | None) -> int:
    return max(1, chunk if chunk is not None else CHUNK_ENTRIES // (n * n))


def _stacked(
    base: System,
    params: Sequence[Parameter],
    delta: np.ndarray,
    build: Builder | None,
    values: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(c, n, n) M and K of a chunk of variants (Δp ``delta`` (c, P), absolute ``values``)."""
    n = base.size
    c = delta.shape[0]
    affine = [j for j, p in enumerate(params) if p.affine]
    rebuild = [j for j, p in enumerate(params) if not p.affine]
    if rebuild:
        if build is None:
            raise ModelError("a parameter that is not affine needs a builder to rebuild variants")
        M = np.empty((c, n, n))
        K = np.empty((c, n, n))
        for v in range(c):
            s = build({params[j].name: float(values[v, j]) for j in range(len(params))})
            M[v], K[v] = s.M, s.K
        return M, K
    dM = np.stack([params[j].dM for j in affine]).reshape(len(affine), n * n)
    dK = np.stack([params[j].dK for j in affine]).reshape(len(affine), n * n)
    M = base.M + (delta[:, affine] @ dM).reshape(c, n, n)
    K = base.K + (delta[:, affine] @ dK).reshape(c, n, n)
    return M, K


def _standard_form(
    base: System,
    params: Sequence[Parameter],
    delta: np.ndarray,
    build: Builder | None,
    values: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(c, n, n) A = L⁻¹·K·L⁻ᵀ and L⁻ᵀ (stacked or (n, n)) for a chunk."""
    n = base.size
    fixed_mass = all(p.affine and not np.any(p.dM) for p in params)
    if fixed_mass:  # A₀ and each ∂A symmetric to the last bit, so every A is too
        Linv = np.linalg.inv(np.linalg.cholesky(base.M))
        A0 = Linv @ base.K @ Linv.T
        dA = np.stack([Linv @ p.dK @ Linv.T for p in params])
        A0 = 0.5 * (A0 + A0.T)
        dA = 0.5 * (dA + dA.transpose(0, 2, 1))
        A = A0 + (delta @ dA.reshape(len(params), n * n)).reshape(-1, n, n)
        return A, Linv.T
    M, K = _stacked(base, params, delta, build, values)
    Linv = np.linalg.inv(np.linalg.cholesky(M))
    A = Linv @ K @ Linv.transpose(0, 2, 1)
    return 0.5 * (A + A.transpose(0, 2, 1)), Linv.transpose(0, 2, 1)


def _mac_pairs(before: np.ndarray, shapes: np.ndarray, unit: bool = False) -> np.ndarray:
    """(c, m): for each k, the column of ``shapes[k]`` paired by MAC with column j of
    ``before[k]`` (both (c, n, m)); one-to-one. ``unit``: columns already have unit norm."""
    mac = (before.transpose(0, 2, 1) @ shapes) ** 2
    if not unit:
        norms = (before**2).sum(axis=1)[:, :, None] * (shapes**2).sum(axis=1)[:, None, :]
        mac = mac / np.where(norms > 0.0, norms, 1.0)
    assign = mac.argmax(axis=2)
    m = assign.shape[1]
    clash = np.flatnonzero(np.sort(assign, axis=1) != np.arange(m)[None, :]).tolist()
    for k in sorted({i // m for i in clash}):  # ties: one-to-one pairing by descending MAC
        assign[k] = [c for _, c in pair_modes(mac[k])]
    return assign


def _compose(first: np.ndarray, assign: np.ndarray) -> np.ndarray:
    """(c, m) idx with idx[k] = assign[k][idx[k − 1]] and idx[−1] = ``first``.

    Most steps pair each mode with itself; only the others (crossings) are composed, one by
    one, and each result holds until the next of them.
    """
    moved = np.flatnonzero(np.any(assign != np.arange(assign.shape[1]), axis=1))
    idx = np.empty_like(assign)
    current, start = np.asarray(first), 0
    for k in moved:
        idx[start:k] = current
        current = assign[k][current]
        start = k
    idx[start:] = current
    return idx


@dataclass(frozen=True)
class ChunkSolution:
    """One chunk's eigenvalues λ [rad²/s²] (c, n), elastic columns in the chunk's own tracked
    order (ascending at its first variant), with the elastic shapes (n, m) of its first and
    last variant in that order, for stitching chunks together (None without tracking)."""

    lam: np.ndarray
    first: np.ndarray | None
    last: np.ndarray | None


def solve_chunk(
    base: System,
    params: Sequence[Parameter],
    block: np.ndarray,
    track: bool,
    build: Builder | None,
    n_rigid: int,
    reference: np.ndarray | None = None,
) -> ChunkSolution:
    """Eigenvalues of the variants ``block`` (c, P): a task on its own, so that chunks can run
    anywhere (a process pool, a Dask cluster) and be stitched by :func:`solve_variants`."""
    p0 = np.array([p.base for p in params])
    A, LinvT = _standard_form(base, params, block - p0, build, block)
    r = n_rigid
    if not track:
        return ChunkSolution(np.linalg.eigvalsh(A), None, None)
    if reference is not None:
        lam, Y = np.linalg.eigh(A)
        shapes = (LinvT @ Y)[:, :, r:]
        idx = _mac_pairs(np.broadcast_to(reference, shapes.shape), shapes)
        lam = np.concatenate([lam[:, :r], np.take_along_axis(lam[:, r:], idx, axis=1)], axis=1)
        return ChunkSolution(lam, shapes[0], shapes[-1][:, idx[-1]])
    lam = np.linalg.eigvalsh(A)
    steps = _possible_swaps(A, lam[:, r:])
    need = np.union1d(np.union1d(steps, steps - 1), [0, A.shape[0] - 1])
    _, Y = np.linalg.eigh(A[need])  # Y = Lᵀ·φ: orthonormal, Yaᵀ·Yb = φaᵀ·M·φb (MAC, unit)
    shapes = dict(zip(need.tolist(), Y[:, :, r:], strict=True))
    m = A.shape[1] - r
    assign = np.broadcast_to(np.arange(m), (A.shape[0], m)).copy()
    if steps.size:
        before = np.stack([shapes[k - 1] for k in steps.tolist()])
        after = np.stack([shapes[k] for k in steps.tolist()])
        assign[steps] = _mac_pairs(before, after, unit=True)
    idx = _compose(np.arange(m), assign)
    lam = np.concatenate([lam[:, :r], np.take_along_axis(lam[:, r:], idx, axis=1)], axis=1)
    return ChunkSolution(lam, shapes[0], shapes[A.shape[0] - 1][:, idx[-1]])


def _possible_swaps(A: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Steps k (variant k − 1 to k) across which two elastic modes may exchange their order.

    Along the segment A(t) = A_{k−1} + t·ΔA each eigenvalue branch moves by at most ‖ΔA‖₂
    (Weyl's inequality; the branches of a symmetric one-parameter family are analytic, Rellich
    1937, Kato, Perturbation Theory, 1966, §II.6), so branches that start more than 2·‖ΔA‖ apart
    cannot meet, and the shapes turn by at most ~‖ΔA‖/gap < ½ rad (first-order perturbation):
    the MAC pairs every mode with itself. Only the other steps need shapes and a MAC;
    ‖ΔA‖_F ≥ ‖ΔA‖₂ keeps the test on the safe side. ``lam`` (c, m) ascending, elastic only."""
    if A.shape[0] < 2 or lam.shape[1] < 2:
        return np.zeros(0, dtype=int)
    jump = np.sqrt(((A[1:] - A[:-1]) ** 2).sum(axis=(1, 2)))
    gap = np.diff(lam[:-1], axis=1).min(axis=1)
    return np.flatnonzero(gap <= 2.0 * jump) + 1


Mapper = Callable[
    [Callable[[np.ndarray], ChunkSolution], list[np.ndarray]], Iterable[ChunkSolution]
]
"""map(function, blocks) -> the chunk solutions in order: the builtin ``map`` by default, or a
distributed one chosen by the caller (the executor is picked at the edge, not here)."""


def solve_variants(
    base: System,
    params: Sequence[Parameter],
    values: np.ndarray,
    *,
    track: bool = True,
    build: Builder | None = None,
    chunk: int | None = None,
    n_rigid: int | None = None,
    reference: np.ndarray | None = None,
    mapper: Mapper | None = None,
) -> VariantModes:
    """Natural frequencies of every variant ``values`` (N, P) of ``base`` (columns as ``params``).

    ``track`` follows each mode by MAC with the previous variant (order ``values`` so that
    neighbours are consecutive: see :func:`grid_values`); each chunk tracks from its own first
    variant and the chunks are stitched by MAC between one's last and the next one's first
    variant, so the result does not depend on where the chunks run. ``chunk`` bounds the
    variants solved at once (default: :data:`CHUNK_ENTRIES` matrix entries). ``n_rigid`` :
    rigid-body modes (default: one per connected part of ``base``), reported at exactly 0 Hz.
    ``reference`` : (n, n − n_rigid) elastic shapes to pair every variant with instead of its
    predecessor (for scattered samples around a nominal design, as in a Monte Carlo study).
    ``mapper`` : how chunks are mapped (default: the builtin ``map``, one chunk at a time).
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    if values.shape[1] != len(params):
        raise ModelError(f"values have {values.shape[1]} columns for {len(params)} parameters")
    n = base.size
    r = len(base.components()) if n_rigid is None else n_rigid
    size = _chunk_size(n, chunk)
    blocks = [values[start : start + size] for start in range(0, values.shape[0], size)]
    task = partial(
        solve_chunk, base, tuple(params), track=track, build=build, n_rigid=r, reference=reference
    )
    out = np.empty((values.shape[0], n))
    order = np.arange(n - r)  # global tracked mode t -> column of the current chunk
    last: np.ndarray | None = None
    start = 0
    for part in (mapper or map)(task, blocks):
        lam = part.lam
        if track and reference is None:
            if last is not None and part.first is not None:
                step = _mac_pairs(last[None], part.first[None], unit=True)[0]
                order = step[order]
            lam = np.concatenate([lam[:, :r], lam[:, r:][:, order]], axis=1)
            last = part.last
        lam[:, :r] = 0.0
        out[start : start + lam.shape[0]] = np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)
        start += lam.shape[0]
        advance("variants", start, values.shape[0])
    rebuilt = tuple(p.name for p in params if not p.affine)
    return VariantModes(values, out, track, r, rebuilt)


def grid_values(axes: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The grid of ``axes`` (one 1-D array per parameter) as (N, P) values in snake order, so
    that consecutive variants are neighbours, and the permutation ``order`` that puts the
    solution rows back on the grid: ``result[order].reshape(shape)``, C order."""
    axes = [np.asarray(a, dtype=float) for a in axes]
    shape = tuple(a.size for a in axes)
    index = np.indices(shape).reshape(len(shape), -1).T  # C order
    snake = index.copy()
    if len(shape) == 2:  # reverse every other row of the last axis
        odd = snake[:, 0] % 2 == 1
        snake[odd, 1] = shape[1] - 1 - snake[odd, 1]
    elif len(shape) > 2:
        raise ModelError("grids of more than two parameters are not supported")
    values = np.column_stack([axes[j][snake[:, j]] for j in range(len(shape))])
    flat = np.ravel_multi_index(snake.T, shape)
    order = np.empty_like(flat)
    order[flat] = np.arange(flat.size)
    return values, order


def loop_variants(build: Builder, names: Sequence[str], values: np.ndarray) -> np.ndarray:
    """(N, n) ascending natural frequencies [Hz] by one full modal solution per variant: the
    reference the batched solver is tested against, and its fallback."""
    from .modal import solve_modes

    return np.array(
        [solve_modes(build(dict(zip(names, row, strict=True)))).frequencies_hz for row in values]
    )
