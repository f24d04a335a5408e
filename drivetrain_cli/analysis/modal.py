"""Undamped modes of the semi-definite torsional system K·φ = ω²·M·φ (paper Eq 1).

Solved as a symmetric standard problem through the Cholesky factor of M (M = L·Lᵀ,
A = L⁻¹·K·L⁻ᵀ), which keeps the start-up free of scipy. Rigid-body modes are built exactly from
the kinematics of each connected part (the null space of the spring deflections) and reported at
0 Hz; the elastic modes come from the eigen-solution and are M-orthogonal to them.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import ModelError
from ..model.subspace import canonical_basis, ranking
from ..model.system import System, stiffest
from .describe import (
    CLUTCH,
    KINDS,
    SECOND_GROUP_SHARE,
    ModeCharacter,
    characterise,
    group_kinds,
    no_clutch_role,
    strain_energy_fractions,
)
from .eigensolve import eigenpairs
from .results import PlotHandle, Results, ResultTable


class PrecisionWarning(UserWarning):
    """The eigen-solution lost digits: the model is badly scaled or nearly locked."""


#: elastic modes the mode-shape figure draws when not told which
SHAPE_PANELS = 4


@dataclass(frozen=True, repr=False)
class ModalResult(Results):
    """Modes of a :class:`System`.

    omega : (m,) natural circular frequencies [rad/s], ascending, rigid-body modes exactly 0.
    shapes : (n, m) mass-normalised shapes, φᵀ·M·φ = I [rad/√(kg·m²)].
    n_rigid : number of rigid-body modes (one per connected part).
    refer_to : the DOF whose shaft the shapes of the table, CSV and JSON are referred to
    (None: as they are); the figure refers them to the engine's shaft unless this is set.
    damping : the damping model (:mod:`.damping`) the forced response adds to the couplings'
    dampers; the damped-modes table includes it, so that its C is the FRF's (None: none).
    torques : whether the table, CSV and JSON show each mode's torque distribution
    (:meth:`modal_torques`).

    Rule for results objects: what takes no argument is an attribute or a property (computed
    once on first use where it costs work: :attr:`characters`, :attr:`descriptions`,
    :attr:`energy_fractions`); what takes arguments is a method (:meth:`scaled_shapes`,
    :meth:`select`).
    """

    kind = "modes"

    system: System
    omega: np.ndarray
    shapes: np.ndarray
    n_rigid: int
    refer_to: str | None = None
    damping: Any = None
    torques: bool = False

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.system.dofs

    @cached_property
    def energy_fractions(self) -> np.ndarray:
        """(n_springs, m) share [-] of each mode's strain energy in each spring (0 if rigid)."""
        fractions = strain_energy_fractions(self.system, self.shapes)
        fractions[:, self.omega == 0.0] = 0.0
        fractions.flags.writeable = False
        return fractions

    @cached_property
    def characters(self) -> tuple[ModeCharacter, ...]:
        """(m,) each mode's kind and the springs holding its strain energy (analysis.describe)."""
        return characterise(self.system, self.energy_fractions, self.omega)

    @cached_property
    def descriptions(self) -> tuple[str, ...]:
        """(m,) text rendered from :attr:`characters`, e.g. ``"driveline surging (axles)"``."""
        return tuple(c.description for c in self.characters)

    def scaled_shapes(self, refer_to: str | None = None) -> np.ndarray:
        """Shapes scaled to max |φ| = 1, largest entry positive, optionally referred to a shaft.

        Referring divides each DOF by its kinematic ratio θ_dof/θ_ref (its gear ratio to the
        reference), so a rigid-body mode is flat across the gearbox.
        """
        shapes = self.shapes.copy()
        if refer_to is not None:
            shapes = shapes / kinematic_ratios(self.system, refer_to)[:, None]
        peak = peak_entries(shapes)
        return shapes / np.where(peak == 0.0, 1.0, peak)

    def modal_torques(self) -> np.ndarray:
        """(springs, m) each spring's modal torque k·d·φ [N·m, N for a mesh] with φ scaled to
        max |φ| = 1 rad, largest entry positive (:meth:`scaled_shapes`, not referred): the
        torque distribution of each mode (Den Hartog, Mechanical Vibrations, 1985, §5.6)."""
        shapes = self.scaled_shapes()
        return np.array(
            [s.stiffness * (s.deflection @ shapes) for s in self.system.springs]
        ).reshape(len(self.system.springs), shapes.shape[1])

    def _torque_view(self) -> dict[str, Any]:
        """Columns of :meth:`modal_torques`: coupling, unit, then one per mode."""
        T = self.modal_torques()
        f = self.frequencies_hz
        return {
            "coupling": [s.name for s in self.system.springs],
            "unit": ["N" if s.element == "mesh" else "N*m" for s in self.system.springs],
            **{f"mode_{k} ({f[k]:.3f} Hz)": T[:, k] for k in range(len(self.omega))},
        }

    def to_mat(self, path: str) -> None:
        """Write the modes as a .mat file (variables in :mod:`drivetrain_cli.report.matlab`)."""
        from ..report.matlab import modes_mat

        with open(path, "wb") as handle:
            handle.write(modes_mat(self))

    def matching(self, selector: str) -> tuple[int, ...]:
        """Modes ``selector`` names (any case): a kind (:data:`~.describe.KINDS`) names the modes
        of that kind only; any other name the modes whose dominant group, or the spring holding
        their largest share, is called so."""
        wanted = selector.strip().lower()
        if wanted in KINDS:
            return tuple(k for k, c in enumerate(self.characters) if c.kind == wanted)
        return tuple(
            k
            for k, c in enumerate(self.characters)
            if c.springs and wanted in (c.groups[0][0].lower(), c.springs[0].name.lower())
        )

    def select(self, selector: int | str) -> int:
        """The one mode ``selector`` names: an index, or a kind/group/spring (:meth:`matching`).

        No match, or more than one, is a :class:`~drivetrain_cli.errors.ModelError` that names
        the candidates; a selector never falls back to a guess.
        """
        f = self.frequencies_hz
        if not isinstance(selector, str):
            if not 0 <= selector < self.omega.size:
                raise ModelError(
                    f"mode {selector} does not exist; modes are 0..{self.omega.size - 1}"
                )
            return int(selector)
        found = self.matching(selector)
        if len(found) == 1:
            return found[0]
        if found:
            listed = ", ".join(f"{k} ({self.descriptions[k]}, {f[k]:.2f} Hz)" for k in found)
            raise ModelError(
                f"{selector!r} names {len(found)} modes: {listed}; select one by its index"
            )
        wanted = selector.strip().lower()
        kinds = group_kinds(self.system)
        holders = [
            f"{100 * c.share(g):.0f} % of mode {k} ({self.descriptions[k]}, {f[k]:.2f} Hz)"
            for k, c in enumerate(self.characters)
            for g, _ in c.groups
            if wanted in (g.lower(), kinds.get(g)) and c.share(g) > SECOND_GROUP_SHARE
        ]
        hint = (
            f"; the {selector!r} springs hold {', '.join(holders)}, but dominate no mode of that "
            "kind: select one by its index"
            if holders
            else ""
        )
        known = "; ".join(
            f"{k}: {d} ({c.kind})"
            for k, (d, c) in enumerate(zip(self.descriptions, self.characters, strict=True))
        )
        what = "of kind" if wanted in KINDS else "led by a spring or group named"
        if wanted == CLUTCH and not self.system.roles.get("clutch"):
            hint += "; " + no_clutch_role(self.system, self.characters)
        raise ModelError(f"no mode is {what} {selector!r}{hint}; the modes are {known}")

    # --- results views (analysis.results): the rows, CSVs, JSON and figure of `modes` -------

    @property
    def title(self) -> str:
        return f"{self.system.name}: {self.system.size} DOFs, {self.n_rigid} rigid-body mode(s)"

    def columns(self) -> dict[str, Sequence[Any]]:
        """The modes as `drivetrain modes` prints them."""
        return {
            "mode": list(range(len(self.omega))),
            "frequency [Hz]": self.frequencies_hz,
            "description": list(self.descriptions),
        }

    @cached_property
    def damped(self) -> dict[str, Any]:
        """Columns of the damped (complex) modes when dampers sit on couplings, else empty."""
        from .complex_modes import damped_modes

        full = self.system.has_dampers and len(self.omega) == self.system.size
        return damped_modes(self, self.damping).columns() if full else {}

    def table(self) -> ResultTable:
        more = ()
        if self.damped:
            from .damping import damping_label

            extra = "" if self.damping is None else f" + {damping_label(self.damping)}"
            title = f"{self.system.name}: damped modes (dampers on couplings{extra})"
            more = (ResultTable(title, self.damped),)
        if self.torques:
            title = f"{self.system.name}: modal torques k·d·φ, max |φ| = 1 rad"
            more = (*more, ResultTable(title, self._torque_view()))
        return ResultTable(self.title, self.columns(), more=more)

    def payload(self) -> dict[str, Any]:
        """The `modes --json` document (shapes scaled to max |φ| = 1, referred if asked)."""
        shapes = self.scaled_shapes(self.refer_to)
        document: dict[str, Any] = {
            "model": self.system.name,
            "dofs": list(self.dofs),
            "modes": [
                {
                    "index": k,
                    "frequency_hz": float(self.frequencies_hz[k]),
                    "description": self.descriptions[k],
                    "character": self.characters[k].to_dict(),
                    "shape": shapes[:, k].tolist(),
                }
                for k in range(len(self.omega))
            ],
        }
        if self.damped:
            rows = zip(*self.damped.values(), strict=True)
            document["damped_modes"] = [dict(zip(self.damped, row, strict=True)) for row in rows]
        if self.torques:
            view = self._torque_view()
            document["modal_torques"] = {
                "couplings": view["coupling"],
                "units": view["unit"],
                "torque": self.modal_torques().T,  # (modes, couplings), max |φ| = 1 rad
            }
        return document

    def csv_tables(self) -> dict[str, dict[str, Any]]:
        """``modes.csv`` (frequencies) and ``mode_shapes.csv`` (one column per mode)."""
        shapes = self.scaled_shapes(self.refer_to)
        f = self.frequencies_hz
        return {
            "modes.csv": {
                "mode": list(range(len(self.omega))),
                "frequency_hz": f,
                "omega_rad_s": self.omega,
                "description": list(self.descriptions),
            },
            "mode_shapes.csv": {
                "dof": list(self.dofs),
                **{f"mode_{k} ({f[k]:.3f} Hz)": shapes[:, k] for k in range(len(self.omega))},
            },
            **({"modal_torques.csv": self._torque_view()} if self.torques else {}),
        }

    def plot(self, ax: Any = None, modes: Sequence[int] | None = None) -> PlotHandle:
        """Mode shapes, one panel per mode (default: the first :data:`SHAPE_PANELS` elastic
        ones), referred to ``refer_to`` or the engine's shaft, so a geared shape reads like a
        chain. ``ax``: one Axes (every mode overlaid) or one per mode. Returns its handle."""
        from ..report.plots.modes import ShapeSet, mode_shapes_figure

        if modes is None:
            elastic = list(range(self.n_rigid, len(self.omega))) or list(range(len(self.omega)))
            modes = elastic[:SHAPE_PANELS]
        ref = self.refer_to or self.system.roles.get("engine")
        shape_set = ShapeSet(
            self.system.name,
            self.dofs,
            self.frequencies_hz,
            self.scaled_shapes(ref),
            self.descriptions,
        )
        said = f", referred to {ref} (each DOF over its speed ratio)" if ref else ""
        title = f"{self.system.name}: mode shapes{said}"
        return PlotHandle.of(mode_shapes_figure([shape_set], list(modes), title, axes=ax), ax)


def peak_entries(shapes: np.ndarray) -> np.ndarray:
    """(m,) the entry of largest modulus of each column of ``shapes`` (n, m), with its sign."""
    return np.take_along_axis(shapes, np.abs(shapes).argmax(axis=0)[None, :], axis=0)[0]


def rigid_body_modes(system: System) -> np.ndarray:
    """(n, r) mass-normalised rigid-body modes, one per connected part of the DOF graph.

    Computed once at assembly from the parts and the speed ratios (:attr:`System.rigid_modes`).
    """
    return system.rigid_modes.copy()


def kinematic_ratios(system: System, reference: str) -> np.ndarray:
    """θ_dof/θ_ref of every DOF in rigid-body motion (1 for DOFs not connected to ``reference``).

    A part with several rigid-body motions (a power split) has no single ratio: it gets the
    first motion of :func:`motion_basis`, the one with ``reference`` at 1 and the other basis
    DOFs at rest.
    """
    ref = system.index(reference)
    ratios = np.ones(system.size)
    touching = [m for m in system.free_motion.T if abs(m[ref]) > 1e-12]
    if len(touching) > 1:
        touching = [motion_basis(system, reference)[:, 0]]
    for mode in touching:  # a grounded part's ratios too (ground released)
        support = np.abs(mode) > 1e-12
        ratios[support] = mode[support] / mode[ref]
    return ratios


def motion_basis(system: System, reference: str) -> np.ndarray:
    """(n, r) speed ratios of the r rigid-body motions of ``reference``'s part, in reduced
    echelon form: motion j has its basis DOF at 1 and the other basis DOFs at rest. The basis
    DOFs are picked greedily, ``reference`` first, then by inertia M_ii (largest first), then
    name: from the topology and the inertias, never the declaration order (Strang, Linear
    Algebra and Its Applications, 4th ed., 2006, §2.2, reduced row echelon form)."""
    ref = system.index(reference)
    motions = np.array([m for m in system.free_motion.T if abs(m[ref]) > 1e-12]).T
    if motions.size == 0:
        return np.zeros((system.size, 0))
    mass = system.M.diagonal()  # dense or scipy.sparse
    others = sorted(
        (i for i in range(system.size) if i != ref), key=lambda i: (-mass[i], system.dofs[i])
    )
    basis = motions.copy()
    k = 0  # motions 0..k-1 are done: 1 at their basis DOF, 0 at the others
    for i in (ref, *others):
        if k == basis.shape[1]:
            break
        j = k + int(np.argmax(np.abs(basis[i, k:])))
        if abs(basis[i, j]) <= 1e-9 * np.abs(basis).max():
            continue
        basis[:, [k, j]] = basis[:, [j, k]]
        basis[:, k] /= basis[i, k]
        for m in range(basis.shape[1]):
            if m != k:
                basis[:, m] -= basis[i, m] * basis[:, k]
        k += 1
    basis[np.abs(basis) <= 1e-12 * np.abs(basis).max()] = 0.0
    return basis


PRECISION_LIMIT = 1e-6
"""Relative eigenvalue error above which :func:`solve_modes` warns (frequencies to ~6 digits)."""


def eigenvalue_error_bound(lam: float, lam_max: float) -> float:
    """Relative error bound of eigenvalue ``lam`` from a backward-stable symmetric solver.

    The computed eigenvalues of A are exact for A + E with ‖E‖₂ ≲ ε·‖A‖₂, so
    |δλ| ≤ ε·λ_max (Weyl; Golub & Van Loan, Matrix Computations, 4th ed., Thm 8.1.5 and §8.4),
    and |δλ|/λ ≤ ε·λ_max/λ; the natural frequency's relative error is half that.
    """
    return float(np.finfo(float).eps * lam_max / max(lam, np.finfo(float).tiny))


def _rayleigh_quotients(system: System, shapes: np.ndarray) -> np.ndarray:
    """ω² = Σ k·(d·φ)² / φᵀ·M·φ [rad²/s²] from the spring energies, a sum of positive terms.

    With an eigenvector error δ the quotient errs by O(δ²) (Parlett, The Symmetric Eigenvalue
    Problem, 1998, §4.6), and it does not suffer the cancellation of K·φ in a badly scaled model.
    """
    if not system.springs:
        return np.zeros(shapes.shape[1])
    k = np.array([s.stiffness for s in system.springs])
    energy = k @ system.deflect(shapes) ** 2
    return energy / np.einsum("ij,ij->j", shapes, system.mass_times(shapes))


def _canonical_clusters(system: System, shapes: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """``shapes`` with the modes of each repeated eigenvalue (relative gap of ω² below 1e-8,
    e.g. the planet modes of equally spaced planets) in the canonical basis of their eigenspace
    (:func:`~drivetrain_cli.model.subspace.canonical_basis`): any basis of it is as valid, and
    this one does not depend on the declaration order. Entries below 1e-12 of a mode's peak
    are the solver's round-off on DOFs the mode leaves at rest, and are set to 0."""
    repeated = np.flatnonzero(np.diff(lam) <= 1e-8 * lam[1:]) if lam.size > 1 else []
    if not len(repeated) or (hasattr(system.M, "tocsr") and not system.diagonal_mass):
        return shapes
    mass = np.asarray(system.M.diagonal()) if system.diagonal_mass else np.asarray(system.M)
    order = ranking(mass, system.dofs)
    shapes = shapes.copy()
    start = 0
    while start < lam.size:
        end = start + 1
        while end < lam.size and lam[end] - lam[end - 1] <= 1e-8 * lam[end]:
            end += 1
        if end - start > 1:
            block = canonical_basis(shapes[:, start:end], mass, order)
            block[np.abs(block) <= 1e-12 * np.abs(block).max(axis=0)] = 0.0  # round-off at rest
            shapes[:, start:end] = block
        start = end
    return shapes


def _too_stiff(system: System, what: str) -> ModelError:
    """The error of a model too badly scaled to solve: it names the stiffest coupling."""
    name, k, _ = stiffest(system)
    return ModelError(
        f"coupling {name!r}: its stiffness {k:.3g} {what}; double precision resolves natural "
        "frequencies that span less than a factor of about 10^6 (a coupling this stiff is "
        "rigid: make it a weld)",
        coupling=name,
        field="stiffness",
        reason="too_stiff",
    )


def solve_modes(system: System, n_modes: int | None = None) -> ModalResult:
    """Natural frequencies and mass-normalised mode shapes of ``system``.

    ``n_modes`` keeps the lowest modes (rigid-body modes included); None keeps all.
    """
    rigid = rigid_body_modes(system)
    r = rigid.shape[1]
    with np.errstate(over="ignore", invalid="ignore"):
        lam, X, scale = eigenpairs(system, n_modes)
    if not (np.isfinite(scale) and np.isfinite(lam).all() and np.isfinite(X).all()):
        raise _too_stiff(system, "overflows double precision in the eigenvalue problem")
    if r and lam[r - 1] > 1e-8 * scale:
        warnings.warn(
            f"{system.name}: rigid-body eigenvalue {lam[r - 1]:.3g} is not small against "
            f"{scale:.3g}; results may have lost precision",
            PrecisionWarning,
            stacklevel=2,
        )
    if r < lam.size and lam[r] < 1e-12 * scale:
        raise _too_stiff(
            system,
            f"puts the largest eigenvalue at {scale:.3g} rad²/s², so the lowest elastic one, "
            f"{lam[r]:.3g}, is within round-off of zero and cannot be resolved",
        )
    elif r < lam.size and eigenvalue_error_bound(lam[r], scale) > PRECISION_LIMIT:
        warnings.warn(
            f"{system.name}: badly scaled model (highest/lowest natural frequency "
            f"{np.sqrt(scale / lam[r]):.3g}); the lowest natural frequencies may carry a relative "
            f"error up to {eigenvalue_error_bound(lam[r], scale) / 2:.1g}",
            PrecisionWarning,
            stacklevel=2,
        )
    elastic = X[:, r:]
    if r:  # M-orthogonalise against the exact rigid-body modes (eigh only knows approximate ones)
        elastic = elastic - rigid @ (rigid.T @ system.mass_times(elastic))
        elastic = elastic / np.sqrt(np.einsum("ij,ij->j", elastic, system.mass_times(elastic)))
    refined = _rayleigh_quotients(system, elastic)
    order = np.argsort(refined, kind="stable")  # repeated roots may swap by an ulp
    elastic = _canonical_clusters(system, elastic[:, order], refined[order])
    omega = np.concatenate([np.zeros(r), np.sqrt(refined[order])])
    shapes = np.hstack([rigid, elastic])
    shapes = shapes * np.sign(peak_entries(shapes))
    if n_modes is not None:
        omega, shapes = omega[:n_modes], shapes[:, :n_modes]
    return ModalResult(system, omega, shapes, r)
