"""First-order (state-space) model of M·θ̈ + C·θ̇ + K·θ = b·T, continuous and zero-order hold.

States x = [θ; θ̇] (2n,) in the DOF basis [rad; rad/s], one torque input T [N·m] at a DOF or a
node (``b = System.selector(name)``, virtual work), outputs y = C·x + D·T at DOFs or nodes:

    A = [[0, I], [−M⁻¹K, −M⁻¹C_total]],   B = [[0], [M⁻¹b]]

(Franklin, Powell & Emami-Naeini, Feedback Control of Dynamic Systems, §7.2; Ewins, Modal
Testing, 2000, §2.7). C_total is the couplings' dampers plus the config's modal (or Rayleigh)
damping made explicit as the matrix M·Φ·diag(2ζ·ω)·Φᵀ·M (Clough & Penzien, Dynamics of
Structures, 1993, ch. 12), with ζ from :func:`~.damping.damping_ratios`: the damping
:func:`~.frf.frequency_response` applies, so C·(iωI − A)⁻¹·B + D is its FRF. Rigid-body modes
stay undamped (each gives a double eigenvalue 0 of A).

Output rows for a selector s: angle [s, 0]; speed [0, s]; acceleration
s·[−M⁻¹K, −M⁻¹C_total] with D = s·M⁻¹·b (the input reaches the acceleration directly).

With a sample time dt the zero-order-hold model is x[k+1] = Ad·x[k] + Bd·T[k], from
exp([[A, B], [0, 0]]·dt) = [[Ad, Bd], [0, I]] (Franklin, Powell & Workman, Digital Control of
Dynamic Systems, 3rd ed., 1998, §4.3); C and D are unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..errors import ModelError
from ..model.matrices import DENSE_LIMIT
from .coupling_torque import CouplingRow
from .damping import Damping, ModalDamping, damping_ratios, modal_damping_matrix
from .modal import ModalResult
from .results import Results

Quantity = Literal["angle", "speed", "acceleration"]
QUANTITIES: tuple[str, ...] = ("angle", "speed", "acceleration")
UNITS = {"angle": "rad", "speed": "rad/s", "acceleration": "rad/s^2"}


@dataclass(frozen=True, repr=False, eq=False)
class StateSpace(Results):
    """x' = A·x + B·u, y = C·x + D·u (continuous, ``dt`` None), or its zero-order hold.

    A : (2n, 2n) [1/s]. B : (2n, 1) [per N·m, per s]. C : (p, 2n). D : (p, 1) [rad/s² per N·m
    on acceleration rows, else 0]. states : 2n names, ``theta_<dof>`` [rad] then
    ``omega_<dof>`` [rad/s]. inputs : the one torque input [N·m]. outputs : p names
    ``<quantity>_<dof>`` with units in :data:`UNITS`. dt : sample time [s] of a discrete model.
    Ad, Bd : the discrete model's matrices (None when continuous).
    """

    kind = "state-space"

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dofs: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    damping: str
    dt: float | None = None
    Ad: np.ndarray | None = None
    Bd: np.ndarray | None = None
    extra_states: tuple[str, ...] = ()

    @property
    def states(self) -> tuple[str, ...]:
        """``theta_<dof>``, ``omega_<dof>``, then ``slip_<tyre>`` [rad] of each series tyre."""
        names = tuple(f"theta_{d}" for d in self.dofs) + tuple(f"omega_{d}" for d in self.dofs)
        return names + self.extra_states

    def columns(self) -> dict[str, Sequence[Any]]:
        """One row per state: its name and its entry of B [per N·m, per s]."""
        return {"state": list(self.states), "B": list(self.B[:, 0])}

    def payload(self) -> dict[str, Any]:
        """Names, the damping it holds, dt [s] and the matrices (Ad, Bd when discrete)."""
        out = {
            "states": list(self.states),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "damping": self.damping,
            "dt_s": self.dt,
            "A": self.A,
            "B": self.B,
            "C": self.C,
            "D": self.D,
        }
        if self.dt is not None:
            out |= {"Ad": self.Ad, "Bd": self.Bd}
        return out

    def frequency_response(self, frequencies_hz: np.ndarray) -> np.ndarray:
        """(p, f) G(iω) = C·(iωI − A)⁻¹·B + D of the continuous model [output unit per N·m]."""
        w = 2.0 * np.pi * np.asarray(frequencies_hz, dtype=float)
        eye = np.eye(self.A.shape[0])
        Z = 1j * w[:, None, None] * eye[None] - self.A[None]
        X = np.linalg.solve(Z, np.broadcast_to(self.B, (w.size, *self.B.shape)))
        return (self.C @ X)[:, :, 0].T + self.D

    def arrays(self) -> dict[str, np.ndarray]:
        """The model as named arrays (the .npz and .mat variables; see the README)."""
        out = {
            "A": self.A,
            "B": self.B,
            "C": self.C,
            "D": self.D,
            "states": np.array(self.states),
            "inputs": np.array(self.inputs),
            "outputs": np.array(self.outputs),
            "dofs": np.array(self.dofs),
            "damping": np.array(self.damping),
        }
        if self.dt is not None:
            out |= {"Ad": self.Ad, "Bd": self.Bd, "dt": np.array(self.dt)}
        return out

    def to_npz(self, path: str) -> None:
        """Write :meth:`arrays` as an uncompressed .npz (numpy.load reads it back)."""
        from ..report.export import npz_bytes

        with open(path, "wb") as handle:
            handle.write(npz_bytes(self.arrays()))

    def to_mat(self, path: str) -> None:
        """Write :meth:`arrays` as a MATLAB .mat file (scipy.io.savemat; names in the README)."""
        from ..report.matlab import state_space_mat

        with open(path, "wb") as handle:
            handle.write(state_space_mat(self))


def total_damping(modal: ModalResult, damping: Damping | None) -> np.ndarray:
    """(n, n) C_total = C_dampers + M·Φ·diag(2ζ·ω)·Φᵀ·M [N·m·s/rad] (Clough & Penzien ch. 12)."""
    system = modal.system
    zeta = damping_ratios(modal, damping or ModalDamping((0.0,)))
    return _dense(system.C) + modal_damping_matrix(modal, zeta)


def state_space(
    modal: ModalResult,
    input_: str,
    outputs: Sequence[str] | None = None,
    quantity: Quantity = "speed",
    damping: Damping | None = None,
    dt: float | None = None,
    couplings: Sequence[CouplingRow] = (),
) -> StateSpace:
    """The state-space model of ``modal.system`` with a torque input at ``input_``.

    outputs : DOFs or nodes read (default every DOF), each as ``quantity``. damping : the modal
    or Rayleigh model added to the dampers (None: the dampers only). dt : sample time [s] of a
    zero-order-hold discrete model, also returned. ``modal`` must hold every mode.
    couplings : coupling rows (:mod:`.coupling_torque`) read as outputs after those, each its
    torque k·d·θ + c·d·θ̇ [N·m] or mesh force [N] (``torque_<name>``). A spring with a series
    damper (a tyre, Pacejka 2012 §7.2) adds the state w_j (``slip_<name>``) with
    c·ẇ = k·(d·θ − w) and the force k·(d·θ − w) on the DOFs; its torque row reads k·(d·θ − w).
    """
    system = modal.system
    n = system.size
    if n > DENSE_LIMIT:
        raise ModelError(
            f"the state space of {system.name} would be a dense {2 * n}x{2 * n} matrix; "
            f"reduce the model to at most {DENSE_LIMIT} DOFs first (drivetrain reduce)"
        )
    if modal.shapes.shape[1] != n:
        raise ModelError("the state space needs every mode of the system; solve without n_modes")
    if quantity not in QUANTITIES:
        raise ModelError(f"output quantity {quantity!r} is not known; allowed: {QUANTITIES}")
    names = list(outputs) if outputs else list(system.dofs)
    b = system.selector(input_)
    S = np.array([system.selector(name) for name in names])
    M, K = _dense(system.M), _dense(system.K)
    Ct = total_damping(modal, damping)
    Minv_K = np.linalg.solve(M, K)
    Minv_C = np.linalg.solve(M, Ct)
    Minv_b = np.linalg.solve(M, b)
    series = system.series_springs
    size = 2 * n + len(series)
    A = np.zeros((size, size))
    A[:n, n : 2 * n] = np.eye(n)
    A[n : 2 * n, :n] = -Minv_K
    A[n : 2 * n, n : 2 * n] = -Minv_C
    for j, spring in enumerate(series):  # K holds k·d·dᵀ: the state w takes k·w back
        k, c, d = spring.stiffness, spring.series, spring.deflection
        A[n : 2 * n, 2 * n + j] = np.linalg.solve(M, k * d)
        A[2 * n + j, :n] = (k / c) * d
        A[2 * n + j, 2 * n + j] = -k / c
    B = np.zeros((size, 1))
    B[n : 2 * n, 0] = Minv_b
    C = np.zeros((len(names) + len(couplings), size))
    D = np.zeros((len(names) + len(couplings), 1))
    p = len(names)
    if quantity == "angle":
        C[:p, :n] = S
    elif quantity == "speed":
        C[:p, n : 2 * n] = S
    else:
        C[:p] = S @ A[n : 2 * n]
        D[:p, 0] = S @ Minv_b
    slips = [s.name for s in series]
    for i, row in enumerate(couplings, start=p):
        C[i, :n] = row.stiffness * row.deflection
        C[i, n : 2 * n] = row.damping * row.deflection
        if row.series:
            C[i, 2 * n + slips.index(row.name)] = -row.stiffness
    described = f"dampers + {_describe(damping)}" if system.has_dampers else _describe(damping)
    labels = [f"{quantity}_{name}" for name in names] + [f"torque_{r.name}" for r in couplings]
    model = StateSpace(
        A, B, C, D, system.dofs, (f"torque_{input_}",), tuple(labels), described,
        extra_states=tuple(f"slip_{name}" for name in slips),
    )  # fmt: skip
    return discretize(model, dt) if dt is not None else model


def discretize(model: StateSpace, dt: float) -> StateSpace:
    """Zero-order hold of ``model`` at sample time ``dt`` [s]: exp([[A, B], [0, 0]]·dt)
    = [[Ad, Bd], [0, I]] (Franklin, Powell & Workman, Digital Control, §4.3)."""
    if not (np.isfinite(dt) and dt > 0.0):
        raise ModelError(f"the sample time dt must be a finite number > 0 s, got {dt!r}")
    from scipy.linalg import expm

    n, m = model.B.shape
    augmented = np.zeros((n + m, n + m))
    augmented[:n, :n] = model.A
    augmented[:n, n:] = model.B
    E = expm(augmented * dt)
    return StateSpace(
        model.A, model.B, model.C, model.D, model.dofs, model.inputs, model.outputs,
        model.damping, float(dt), E[:n, :n], E[:n, n:], model.extra_states,
    )  # fmt: skip


def _describe(damping: Damping | None) -> str:
    if damping is None:
        return "no modal damping"
    if isinstance(damping, ModalDamping):
        return f"modal damping ratios {list(damping.ratios)} as M·Φ·diag(2ζω)·Φᵀ·M"
    return (
        f"Rayleigh alpha={damping.alpha:g} 1/s, beta={damping.beta:g} s as modal ratios "
        "on the elastic modes, M·Φ·diag(2ζω)·Φᵀ·M"
    )


def _dense(A: object) -> np.ndarray:
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A)  # type: ignore[union-attr]
