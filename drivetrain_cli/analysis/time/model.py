"""The driveline as a nonlinear time-domain model: M·θ̈ + C·θ̇ + K·θ + Dᵀ·f(D·θ, D·θ̇) = T(t).

θ [rad] is the vibratory motion about the mean rotation Ω·r·t (r the speed ratio of each DOF
to the engine in rigid-body motion). The linear couplings keep their K and C. Each nonlinear
coupling is a row d of a deflection matrix D (the same d the assembly uses, k·d·dᵀ being its
linear stiffness), and its law (:mod:`drivetrain_cli.model.nonlinear`) gives the force f along d
from x = D·θ and v = D·θ̇ for all elements at once; Dᵀ·f is the generalised force (virtual work,
Friswell et al., Dynamics of Rotating Machines, 2010, §2.4). Loose wheels carry drag torques
through their selector rows S, Sᵀ·T_drag.

Damping: in contact the time model is the linear model. Its viscous matrix is the one the
linear FRF and orders use, C_lin = C_couplings + M·Φ·diag(2ζ·ω)·Φᵀ·M (paper Eq 29), Φ, ω the
modes of the *tangent* model with every backlash mesh in contact (a staged spring at its tangent
stiffness at the mean torque). The part of C_lin that acts across each backlash mesh, a damper
c_j along its row d_j (its own coupling damping, plus the largest share of the rest that all
meshes can give up together, :func:`mesh_shares`), is taken out and given to the mesh's contact
law: it acts only in contact, no viscous damping acts across a clearance in free flight, and
C_lin is recovered exactly when every mesh is in contact. A
mesh's contact damper 2ζ_c·√(k·m_e) (Kahraman & Singh 1990) is its own coupling damping,
given to the network (:func:`~drivetrain_cli.model.contact.with_contact_dampers`; a config's
network carries it from ``simulate.contact_damping``), so that the linear analyses have it too:
in its linear limit the time model is the linear model, whatever ζ_c.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...errors import ModelError
from ...model.assembly import System, assemble
from ...model.clutch import ClutchCurve
from ...model.contact import effective_masses as mesh_effective_masses
from ...model.contact import with_contact_dampers
from ...model.elements import GearMesh, LinearMesh
from ...model.network import Network, engine_dof
from ...model.nonlinear import BacklashMeshes, Drag, StagedSprings
from ..coupling_torque import CouplingRow, damper_rows
from ..damping import Damping, ModalDamping, damping_ratios, modal_damping_matrix
from ..modal import kinematic_ratios, rigid_body_modes, solve_modes

LINEAR_NOTE = "linear analyses ignore gear backlash (the mesh is taken in contact)"


@dataclass(frozen=True)
class TimeModel:
    """Matrices and nonlinear laws of one driveline, ready for :func:`rhs`.

    system : the linear model (every mesh in contact), for DOF names, roles and the FRF.
    K : (n, n) linear stiffness [N·m/rad], nonlinear couplings taken out.
    C : (n, n) linear damping [N·m·s/rad]: the linear model's (module docstring) less the
        backlash meshes' own dampers, which their contact laws apply.
    backlash, D_b : the backlash meshes and their (k_b, n) deflection rows [m/rad].
    staged, D_s : the staged springs and their (k_s, n) rows [-].
    drag, S_w, ratio_w : the drag laws, (k_w, n) selector rows of the wheels, and their speed
        ratios to the engine [-]. names_b, names_s, names_w : element names.
    K_tangent : (n, n) the tangent stiffness at the operating point, backlash meshes in contact.
    C_contact : (n, n) the contact dampers of the backlash meshes as if in contact.
    dampers : the pure dampers of the network whose ends are nodes of ``system``, as torque
        rows T = c·d·θ̇ (:func:`~drivetrain_cli.analysis.coupling_torque.damper_row`).
    """

    system: System
    K: np.ndarray
    C: np.ndarray
    backlash: BacklashMeshes
    D_b: np.ndarray
    names_b: tuple[str, ...]
    ends_b: tuple[tuple[str, str], ...]
    staged: StagedSprings
    D_s: np.ndarray
    names_s: tuple[str, ...]
    drag: Drag
    S_w: np.ndarray
    ratio_w: np.ndarray
    names_w: tuple[str, ...]
    K_tangent: np.ndarray
    C_contact: np.ndarray
    ratio: np.ndarray
    dampers: tuple[CouplingRow, ...] = ()

    @property
    def n(self) -> int:
        return self.system.size

    def energy(self, theta: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Kinetic plus strain energy [J] of states (n, s): ½θ̇ᵀMθ̇ + ½θᵀKθ + nonlinear parts."""
        M = self.system.M
        e = 0.5 * np.einsum("is,ij,js->s", omega, M, omega)
        e += 0.5 * np.einsum("is,ij,js->s", theta, self.K, theta)
        if self.D_b.shape[0]:
            e += self.backlash.energy(self.D_b @ theta).sum(axis=0)
        if self.D_s.shape[0]:
            e += self.staged.energy(self.D_s @ theta).sum(axis=0)
        return e


def effective_masses(system: System, D: np.ndarray) -> np.ndarray:
    """(k,) m_e = 1/(d·M⁻¹·d) [kg] of each row d [m/rad] of D in ``system`` (Kahraman & Singh
    1990; :func:`~drivetrain_cli.model.contact.effective_masses`)."""
    return mesh_effective_masses(system.M, D)


def mesh_shares(C: np.ndarray, D: np.ndarray) -> np.ndarray:
    """(k,) dampers c_j [N·s/m] along the rows d_j [m/rad] of D that can be taken out of the
    damping matrix C (n, n) [N·m·s/rad] together, C − Σ_j c_j·d_j·d_jᵀ staying positive
    semi-definite for every subset of them: c_j = 1/(λ·P_jj), P = D·C⁺·Dᵀ, λ the largest
    eigenvalue of P's correlation matrix (C − c·d·dᵀ ⪰ 0 iff d ∈ range C and c ≤ 1/(dᵀC⁺d):
    Horn & Johnson, Matrix Analysis, 2nd ed., 2013, §7.3; the scaling by λ makes it joint).
    0 for a row along which C has no damping."""
    if not D.shape[0]:
        return np.zeros(0)
    Cp = np.linalg.pinv(C, rcond=1e-12, hermitian=True)
    residual = D - D @ C @ Cp  # the part of each row outside range C
    inside = np.linalg.norm(residual, axis=1) <= 1e-8 * np.linalg.norm(D, axis=1)
    P = D @ Cp @ D.T
    diag = np.diag(P)
    inside &= diag > 0.0
    out = np.zeros(D.shape[0])
    if inside.any():
        scale = 1.0 / np.sqrt(diag[inside])
        R = scale[:, None] * P[np.ix_(inside, inside)] * scale[None, :]
        out[inside] = 1.0 / (np.linalg.eigvalsh(R)[-1] * diag[inside])
    return out


def build_time_model(
    network: Network,
    *,
    clutch: str | None = None,
    clutch_curve: ClutchCurve | None = None,
    clutch_preload: float = 0.0,
    clutch_friction: np.ndarray | None = None,
    drag: dict[str, tuple[float, float]] | None = None,
    damping: Damping | None = None,
    contact_damping: float = 0.05,
    mean_clutch_angle: float = 0.0,
    slip_speed: float = 0.5,
    system: System | None = None,
) -> TimeModel:
    """The time-domain model of ``network``.

    clutch, clutch_curve : the spring of this coupling name (the ``clutch`` role) follows
        ``clutch_curve``
        (with ``clutch_preload`` [N·m] and ``clutch_friction`` (N,) [N·m] per stage) instead of
        their linear stiffness; ``mean_clutch_angle`` [rad] is where its tangent is taken.
    drag : loose wheel → (T_0 [N·m], c_v [N·m·s/rad]). damping : modal ratios (default 5 %).
    contact_damping : ζ_c [-] of the contact damper given to each backlash mesh of ``network``
        without damping of its own (:func:`~drivetrain_cli.model.contact.with_contact_dampers`),
        before it is assembled: the damper is then in ``system``'s C as in the contact law.
    slip_speed : ω_ε [rad/s] of the drag and clutch-friction regularisation.
    system : an assembled model of ``network`` to use instead of its full assembly, e.g. a
        reduction whose springs keep the couplings' names (each spring's law is looked up by
        name in ``network``); it carries its meshes' dampers as they are (``contact_damping``
        is not applied to it).
    """
    if system is None:
        network = with_contact_dampers(network, contact_damping)
        system = assemble(network)
    if system.series_springs:
        names = ", ".join(repr(sp.name) for sp in system.series_springs)
        raise ModelError(
            f"the time integrator does not carry the series slip state of the tyres {names} "
            "(carcass spring in series with the slip damper) yet; the linear analyses (modes, "
            "frf, orders, export) do"
        )
    K = system.K.copy()
    couplings = {c.name: c for c in network.couplings}
    rows_b, k_b, c_b, gap_b, names_b, ends_b = [], [], [], [], [], []
    rows_s, names_s = [], []
    for spring in system.springs:
        c = couplings.get(spring.name)  # a merged spring of a reduction is linear
        d = spring.deflection
        if isinstance(c, GearMesh | LinearMesh) and c.backlash > 0.0:
            K -= spring.stiffness * np.outer(d, d)
            rows_b.append(d)
            k_b.append(spring.stiffness)
            c_b.append(spring.damping)
            gap_b.append(c.backlash)
            names_b.append(spring.name)
            ends_b.append((c.a, c.b))
        elif clutch_curve is not None and spring.name == clutch:
            K -= spring.stiffness * np.outer(d, d)
            rows_s.append(d)
            names_s.append(spring.name)
    if clutch_curve is not None and len(rows_s) != 1:
        raise ModelError(
            f"the staged clutch law needs the clutch coupling {clutch!r} as a spring of the "
            f"model, found {len(rows_s)}"
        )
    n = system.size
    D_b = np.array(rows_b).reshape(-1, n)
    D_s = np.array(rows_s).reshape(-1, n)
    c_own = np.array(c_b, dtype=float)
    if clutch_curve is not None:
        friction = np.zeros(clutch_curve.size) if clutch_friction is None else clutch_friction
        staged = StagedSprings(
            (clutch_curve,), np.array([clutch_preload]), (np.asarray(friction),), slip_speed
        )
        k_tan = staged.tangent(np.array([mean_clutch_angle]))
    else:
        staged = StagedSprings.plain(())
        k_tan = np.zeros(0)
    K_free = K + D_s.T @ (k_tan[:, None] * D_s)
    K_tangent = K_free + D_b.T @ (np.array(k_b)[:, None] * D_b)
    # the tangent model's springs carry the staged spring's tangent too: the modes' ω² are the
    # Rayleigh quotients of the springs (:func:`~..modal.solve_modes`), so a K alone would
    # pair K_tangent's shapes with the network's stiffness in C = M·Φ·diag(2ζω)·Φᵀ·M
    tangent = {name: float(k) for name, k in zip(names_s, k_tan, strict=True)}
    springs = tuple(
        replace(sp, stiffness=tangent[sp.name]) if sp.name in tangent else sp
        for sp in system.springs
    )
    modal = solve_modes(replace(system, K=K_tangent, springs=springs))
    C_modal = modal_damping_matrix(modal, damping_ratios(modal, damping or ModalDamping()))
    C_rest = system.C - D_b.T @ (c_own[:, None] * D_b)  # the meshes' own dampers taken out
    # only the modal damping has a mesh share that acts in contact alone; a damper element of
    # its own (a shaft's, a damper to ground) is a device that acts whatever the flanks do
    c_lin = mesh_shares(C_modal, D_b)
    C_time = C_rest + C_modal - D_b.T @ (c_lin[:, None] * D_b)
    backlash = BacklashMeshes(np.array(gap_b), np.array(k_b), c_own + c_lin)
    wheels = dict(drag or {})
    S_w = np.array([system.selector(w) for w in wheels]).reshape(-1, n)
    engine = engine_dof(system.roles, system.dofs)
    ratio = kinematic_ratios(system, engine)
    ratio_w = S_w @ ratio
    law = Drag(
        np.array([v[0] for v in wheels.values()], dtype=float),
        np.array([v[1] for v in wheels.values()], dtype=float),
        slip_speed,
    )
    C_contact = D_b.T @ (backlash.damping[:, None] * D_b)
    dampers = tuple(damper_rows(network, system).values())
    return TimeModel(
        system, K, C_time, backlash, D_b, tuple(names_b), tuple(ends_b), staged, D_s,
        tuple(names_s), law, S_w, ratio_w, tuple(wheels), K_tangent, C_contact, ratio, dampers,
    )  # fmt: skip


def rigid_modes(model: TimeModel) -> np.ndarray:
    """(n, r) mass-normalised rigid-body modes of the linear model (every mesh in contact)."""
    return rigid_body_modes(model.system)
