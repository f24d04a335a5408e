"""Frequency response to a unit harmonic torque T·e^{iωt} at one DOF (paper Eqs 29-32).

Receptance H = θ/T [rad/(N·m)], mobility Y = iω·H = θ̇/T (Eq 31) [rad/s/(N·m)], accelerance
−ω²·H = θ̈/T, and motion transmissibility TR_αj = θ̇α/θ̇j = Hαj/Hjj (Eq 32). All amplitudes are
0-peak. With proportional damping the response is the modal sum
H = Σ φr·φrᵀ / (ωr² − ω² + 2i·ζr·ωr·ω) (Ewins, Modal Testing, 2000, Eq 2.68); with dampers on
couplings it is a sum over the complex modes of the first-order system (Ewins §2.7, see
:mod:`.complex_modes`), and :func:`direct_response` solves (K − ω²M + iωC)·θ = T per frequency
as the reference.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import ModelError
from ..model.system import System
from .blas import blas_threads
from .complex_modes import modal_sum_response, state_space_modes
from .coupling_torque import CouplingRow, coupling_responses
from .damping import Damping, ModalDamping, damping_ratios, modal_damping_matrix
from .modal import ModalResult
from .results import PlotHandle, Results


@dataclass(frozen=True, repr=False)
class FrequencyResponse(Results):
    """Receptance of every DOF of ``system`` to a unit torque at ``excitation``.

    excitation : the DOF or node (folded into a DOF by a rigid link) that takes the torque.
    frequencies_hz : (f,) [Hz]. receptance : (n, f) complex [rad/(N·m)], one row per DOF.
    A node's response is ``system.selector(node) @ quantity`` (:meth:`response`).
    method : how it was computed. responses : the DOFs or nodes asked for, which the table,
    CSV, JSON and figure show (empty: every DOF). torque_couplings : the couplings read as
    responses; torque : (t, f) complex, the torque [N·m] or mesh force [N] each carries per unit
    input torque (:mod:`.coupling_torque`); torque_units : "N*m" or "N" of each.
    """

    kind = "frf"

    system: System
    excitation: str
    frequencies_hz: np.ndarray
    receptance: np.ndarray
    method: str
    responses: tuple[str, ...] = ()
    torque_couplings: tuple[str, ...] = ()
    torque: np.ndarray | None = None
    torque_units: tuple[str, ...] = ()

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.system.dofs

    @property
    def omega(self) -> np.ndarray:
        """Circular frequencies ω = 2π·f [rad/s], shape (f,)."""
        return 2.0 * np.pi * self.frequencies_hz

    @property
    def mobility(self) -> np.ndarray:
        """(n, f) θ̇/T = iω·H [rad/s per N·m], paper Eq 31."""
        return 1j * self.omega * self.receptance

    @property
    def accelerance(self) -> np.ndarray:
        """(n, f) θ̈/T = −ω²·H [rad/s² per N·m]."""
        return -(self.omega**2) * self.receptance

    def response(self, quantity: np.ndarray, name: str) -> np.ndarray:
        """(f,) ``quantity`` (one of the (n, f) arrays) at DOF or node ``name``."""
        return self.system.selector(name) @ quantity

    def transmissibility(self, reference: str | None = None) -> np.ndarray:
        """(n, f) TR = θ̇α/θ̇ref = Hα/Href [-], paper Eq 32; ``reference`` defaults to the excitation.

        The reference may be a node; where its receptance vanishes (a DOF the torque does not
        reach, as across neutral) the ratio is undefined and a ModelError says so.
        """
        name = reference or self.excitation
        ref = self.response(self.receptance, name)
        self._check_reference(ref, name)
        ratio = self.receptance / ref
        if name in self.dofs:
            ratio[self.dofs.index(name)] = 1.0  # exactly, not x/x in complex arithmetic
        return ratio

    def _check_reference(self, ref: np.ndarray, name: str) -> None:
        """A ModelError where the reference receptance ``ref`` (f,) of ``name`` vanishes."""
        if np.any(ref == 0.0):
            at = float(self.frequencies_hz[np.flatnonzero(ref == 0.0)[0]])
            raise ModelError(
                f"the transmissibility relative to {name!r} is undefined: {name!r} does not move "
                f"at {at:g} Hz under a torque at {self.excitation!r}"
            )

    def to_uff(
        self,
        path: str,
        binary: bool = False,
        responses: list[str] | None = None,
        quantity: str = "mobility",
    ) -> None:
        """Write the FRFs as UFF dataset 58 (58b if ``binary``), one per response (default every
        DOF); ``quantity`` receptance, mobility or accelerance. Needs the ``uff`` extra (pyuff);
        the fields are documented in :mod:`drivetrain_cli.report.uff`."""
        from ..report.uff import write_uff

        write_uff(self, path, responses, quantity, binary)  # type: ignore[arg-type]

    def to_mat(self, path: str, responses: list[str] | None = None) -> None:
        """Write the FRFs as a .mat file (variables in :mod:`drivetrain_cli.report.matlab`)."""
        from ..report.matlab import frf_mat

        with open(path, "wb") as handle:
            handle.write(frf_mat(self, responses))

    def row(self, dof: str) -> int:
        if dof not in self.dofs:
            raise ModelError(
                f"no DOF named {dof!r}; known DOFs: {', '.join(self.dofs)}",
                dof=dof,
                reason="unknown_dof",
            )
        return self.dofs.index(dof)

    def at(self, quantity: np.ndarray, dof: str, frequency_hz: float) -> complex:
        """``quantity`` (one of the (n, f) arrays) at ``dof``, interpolated to ``frequency_hz``."""
        return interpolate(self.frequencies_hz, self.response(quantity, dof), frequency_hz)

    # --- results views (analysis.results): the rows, CSV, JSON and figure of `frf` -----------

    @property
    def shown(self) -> tuple[str, ...]:
        """The responses shown: those asked for, else every DOF."""
        return self.responses or self.dofs

    @property
    def curves(self) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """(mobility Y, transmissibility TR) of each shown response, (f,) complex each."""
        return (
            {r: self._curve("mobility", r) for r in self.shown},
            {r: self._curve("transmissibility", r) for r in self.shown},
        )

    @cached_property
    def polar(self) -> dict[str, dict[str, dict[str, np.ndarray]]]:
        """|·| and phase [deg] of :attr:`curves`, (f,) read-only each, computed once for the
        CSV and the JSON: ``polar["mobility" | "transmissibility"][response]["abs" | "deg"]``."""
        out: dict[str, dict[str, dict[str, np.ndarray]]] = {}
        for kind in ("mobility", "transmissibility"):
            out[kind] = {}
            for r in self.shown:  # one complex curve at a time
                c = self._curve(kind, r)
                parts = {"abs": np.abs(c), "deg": np.degrees(np.angle(c))}
                for values in parts.values():
                    values.flags.writeable = False
                out[kind][r] = parts
        return out

    def _curve(self, kind: str, name: str) -> np.ndarray:
        """(f,) Y (``kind`` mobility) or TR (transmissibility) of DOF or node ``name``: the
        floats of :meth:`response` of :attr:`mobility` or :meth:`transmissibility`."""
        if kind == "mobility":
            iw = 1j * self.omega
            return self._rows(lambda rows: iw * self.receptance[rows], name)
        ref = self.response(self.receptance, self.excitation)
        self._check_reference(ref, self.excitation)
        at = self.dofs.index(self.excitation) if self.excitation in self.dofs else -1

        def ratio(rows: np.ndarray) -> np.ndarray:
            out = self.receptance[rows] / ref
            out[rows == at] = 1.0  # exactly, as :meth:`transmissibility`
            return out

        return self._rows(ratio, name)

    def _rows(self, quantity: Any, name: str) -> np.ndarray:
        """(f,) :meth:`response` of the (n, f) array whose rows ``quantity(rows)`` gives, from
        the rows the selector of ``name`` picks only (the same floats, without the (n, f) array:
        a DOF's or a geared node's row is one nonzero)."""
        row = self.system.selector(name)
        rows = np.flatnonzero(row)
        if rows.size != 1:
            return row @ quantity(np.arange(row.size))
        return row[rows] @ quantity(rows)

    @property
    def title(self) -> str:
        return (
            f"{self.system.name}: mobility peaks, unit torque at {self.excitation} ({self.method})"
        )

    def columns(self) -> dict[str, Sequence[Any]]:
        """Each response's mobility peaks [Hz] and largest |Y|, as `drivetrain frf` prints."""
        from .peaks import resonance_peaks

        Y, _ = self.curves
        peaks = [resonance_peaks(self.frequencies_hz, np.abs(y)) for y in Y.values()]
        return {
            "response": [f"Y_{r}{self.excitation}" for r in Y],
            "peaks [Hz]": [", ".join(f"{f:.1f}" for f in p) or "-" for p in peaks],
            "max |Y| [rad/s/(N·m)]": [float(np.abs(y).max()) for y in Y.values()],
        }

    def csv_tables(self) -> dict[str, dict[str, Any]]:
        """``frf.csv``: magnitude and phase of Y and TR of every shown response."""
        exc = self.excitation
        columns: dict[str, Any] = {"frequency_hz": self.frequencies_hz}
        for r, y in self.polar["mobility"].items():
            columns[f"Y_{r}{exc}_abs [rad/s/(N*m)]"] = y["abs"]
            columns[f"Y_{r}{exc}_deg [deg]"] = y["deg"]
        for r, tr in self.polar["transmissibility"].items():
            columns[f"TR_{r}{exc}_abs [-]"] = tr["abs"]
            columns[f"TR_{r}{exc}_deg [deg]"] = tr["deg"]
        for name, unit, t in self._torques():
            columns[f"T_{name}/{exc}_abs [{unit}/(N*m)]"] = np.abs(t)
            columns[f"T_{name}/{exc}_deg [deg]"] = np.degrees(np.angle(t))
        return {"frf.csv": columns}

    def _torques(self) -> list[tuple[str, str, np.ndarray]]:
        """(coupling, unit, (f,) complex torque or force per unit input torque) of each
        coupling asked for as a response."""
        if self.torque is None:
            return []
        return list(zip(self.torque_couplings, self.torque_units, self.torque, strict=True))

    def table(self) -> Any:
        """The mobility table, and the coupling torques' peaks when some were asked for."""
        from .peaks import resonance_peaks
        from .results import ResultTable

        base = ResultTable(self.title, self.columns())
        torques = self._torques()
        if not torques:
            return base
        exc = self.excitation
        more = ResultTable(
            f"{self.system.name}: coupling torques per unit torque at {exc}",
            {
                "coupling": [name for name, _, _ in torques],
                "peaks [Hz]": [
                    ", ".join(f"{f:.1f}" for f in resonance_peaks(self.frequencies_hz, np.abs(t)))
                    or "-"
                    for _, _, t in torques
                ],
                "max |T| per N·m": [float(np.abs(t).max()) for _, _, t in torques],
                "unit": [f"{unit}/(N*m)" for _, unit, _ in torques],
            },
        )
        return ResultTable(base.title, base.columns, more=(more,))

    def payload(self) -> dict[str, Any]:
        """The `frf --json` document: |·| and phase [deg] of Y and TR per response."""
        return {
            "excitation": self.excitation,
            "frequency_hz": self.frequencies_hz,
            **{
                kind: {r: dict(parts) for r, parts in curves.items()}
                for kind, curves in self.polar.items()
            },
            **self._torque_payload(),
        }

    def _torque_payload(self) -> dict[str, Any]:
        """``{"torque": {coupling: {"abs", "deg", "unit"}}}`` when couplings were asked for:
        0-peak torque [N·m] or mesh force [N] per unit input torque [N·m], phase [deg]."""
        torques = self._torques()
        if not torques:
            return {}
        return {
            "torque": {
                name: {"abs": np.abs(t), "deg": np.degrees(np.angle(t)), "unit": f"{unit}/(N*m)"}
                for name, unit, t in torques
            }
        }

    def plot(self, ax: Any = None, scale: str = "log") -> PlotHandle:
        """Mobility, its phase and the transmissibility against frequency on a ``scale``
        ('log' or 'linear') axis. ``ax``: one Axes (the mobility only) or three. Returns its
        handle."""
        from ..report.plots.frf import frf_figure

        if scale not in ("log", "linear"):
            raise ModelError(f"scale {scale!r} is not known; allowed: log, linear")
        Y, TR = self.curves
        title = f"{self.system.name}: frequency response to a unit torque at {self.excitation}"
        figure = frf_figure(
            self.frequencies_hz, self.excitation, Y, TR, scale=scale, title=title, axes=ax
        )
        return PlotHandle.of(figure, ax)


FRF_BLOCK = 16384
"""Frequencies computed at a time: the (modes, frequencies) temporaries of one block only
(few blocks: each is one BLAS product, and BLAS threads cost per call)."""


def interpolate(frequencies_hz: np.ndarray, values: np.ndarray, frequency_hz: float) -> complex:
    """Complex ``values`` (f,) on an ascending grid [Hz], linearly interpolated to one frequency.

    A frequency outside the grid is a ModelError rather than the end value np.interp would hold.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if f.size < 1 or np.any(np.diff(f) <= 0.0) or not f[0] <= frequency_hz <= f[-1]:
        raise ModelError(
            f"cannot interpolate to {frequency_hz:g} Hz: it must lie on an ascending grid "
            f"that spans it ({f[0] if f.size else float('nan'):g}-"
            f"{f[-1] if f.size else float('nan'):g} Hz)"
        )
    v = np.asarray(values)
    return complex(np.interp(frequency_hz, f, v.real) + 1j * np.interp(frequency_hz, f, v.imag))


def unit_torque(system: System, name: str) -> np.ndarray:
    """(n,) generalised force [N·m] of a unit torque at DOF or node ``name``.

    A node folded into a DOF by a rigid link gets Tᵀ·e_node (virtual work, Friswell et al. 2010
    §2.4): a gear rigidly meshed to its DOF passes the torque on times its speed ratio. The same
    row reads the node's response (:meth:`System.selector`).
    """
    return system.selector(name)


def series_stiffness(k: float, c: float, omega: np.ndarray) -> np.ndarray:
    """(f,) dynamic stiffness k·iωc/(k + iωc) [N·m/rad] of a spring k in series with a damper c
    (a Maxwell element; a tyre's carcass and slip, Pacejka 2012 §7.2) at ``omega`` [rad/s]."""
    jwc = 1j * np.asarray(omega) * c
    return k * jwc / (k + jwc)


def frequency_grid(fmin: float, fmax: float, points: int, log: bool = False) -> np.ndarray:
    """Frequencies [Hz], linear or logarithmic, endpoints included."""
    if not (0.0 < fmin < fmax < np.inf) or points < 2:
        raise ModelError(f"need 0 < fmin < fmax and points >= 2, got {fmin}, {fmax}, {points}")
    return np.geomspace(fmin, fmax, points) if log else np.linspace(fmin, fmax, points)


def frequency_response(
    modal: ModalResult,
    frequencies_hz: np.ndarray,
    excitation: str,
    damping: Damping | None = None,
    *,
    responses: Sequence[str] | None = None,
    couplings: Sequence[CouplingRow] = (),
) -> FrequencyResponse:
    """Receptance of all DOFs to a unit torque at ``excitation`` over ``frequencies_hz`` (f,) [Hz].

    ``modal`` must hold all modes of its system; ``damping`` defaults to 5 % modal (Eq 29).
    ``responses`` names the DOFs or nodes the results' views show (default: every DOF);
    ``couplings`` the coupling rows whose torques they show as well (:mod:`.coupling_torque`).
    Frequencies must be finite and >= 0. Where the receptance is unbounded (0 Hz on a free
    driveline, whose rigid-body modes are undamped, or an undamped natural frequency) a
    ModelError names the frequency instead of returning inf or round-off noise.
    """
    damping = damping or ModalDamping()
    system = modal.system
    if modal.shapes.shape[1] != system.size:
        raise ModelError("the FRF needs every mode of the system; solve without n_modes")
    force = unit_torque(system, excitation)
    f = np.asarray(frequencies_hz, dtype=float)
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0.0):
        raise ModelError("FRF frequencies must be a 1-D array of finite values >= 0 Hz")
    w = 2.0 * np.pi * f
    zeta = damping_ratios(modal, damping)
    wr = modal.omega
    participation = modal.shapes.T @ force
    excited = np.abs(participation) > 0.0
    H = np.empty((system.size, w.size), dtype=complex) if not system.has_dampers else None
    hits = []
    for start in range(0, w.size, FRF_BLOCK):  # O(n·f) memory, not thrice O(modes·f)
        block = slice(start, start + FRF_BLOCK)
        denominator = _denominator(wr, zeta, w[block])
        hit = _unbounded(denominator, wr, w[block], excited, system.has_dampers)
        if hit is not None:
            hits.append((hit[0], start + hit[1]))
        elif H is not None and not hits:
            weights = np.divide(
                participation[:, None],
                denominator,
                out=np.zeros_like(denominator),
                where=excited[:, None],
            )
            H[:, block] = modal.shapes @ weights
    if hits:
        r, k = min(hits)
        what = "0 Hz on a free driveline" if wr[r] == 0.0 else "an undamped natural frequency"
        raise ModelError(
            f"the receptance is unbounded at {f[k]:g} Hz ({what}, mode {r}); "
            "add damping or leave that frequency out of the grid"
        )
    if H is not None:
        method = "modal superposition"
    else:
        H = modal_sum_response(state_space_modes(modal, damping), force, w)
        method = "complex modal superposition"
    shown = tuple(responses or ())
    for name in shown:
        system.index(name)
    if not couplings:
        return FrequencyResponse(system, excitation, f, H, method, shown)
    torque = coupling_responses(couplings, H, w)
    names = tuple(c.name for c in couplings)
    units = tuple(c.unit for c in couplings)
    return FrequencyResponse(system, excitation, f, H, method, shown, names, torque, units)


def _denominator(wr: np.ndarray, zeta: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(m, f) ωr² − ω² + 2i·ζr·ωr·ω [rad²/s²] of each mode at each frequency (Ewins Eq 2.68)."""
    return wr[:, None] ** 2 - w[None, :] ** 2 + 2j * (zeta * wr)[:, None] * w[None, :]


def _unbounded(
    denominator: np.ndarray, wr: np.ndarray, w: np.ndarray, excited: np.ndarray, dampers: bool
) -> tuple[int, int] | None:
    """(mode, frequency) indices of the first excited mode whose modal ``denominator`` (m, f)
    vanishes at the frequencies ``w`` [rad/s], or None. With dampers on couplings only the
    undamped rigid-body modes count (the dampers may damp an elastic mode)."""
    singular = excited[:, None] & (
        np.abs(denominator) <= 1e-12 * np.maximum(wr[:, None] ** 2, w[None, :] ** 2)
    )
    if dampers:
        singular &= (wr == 0.0)[:, None]
    if not np.any(singular):
        return None
    r, k = (int(v[0]) for v in np.nonzero(singular))
    return r, k


def direct_response(
    modal: ModalResult,
    frequencies_hz: np.ndarray,
    excitation: str,
    damping: Damping | None = None,
) -> np.ndarray:
    """(n, f) receptance by a direct solve of (K − ω²M + iωC)·θ = T at each frequency [rad/(N·m)].

    C is the system's dampers plus the modal damping matrix (Clough & Penzien 1993, ch. 12).
    O(n³·f) time and O(f·n²) memory: the reference that the modal sums are tested against.
    """
    system = modal.system
    zeta = damping_ratios(modal, damping or ModalDamping())
    C = system.C + modal_damping_matrix(modal, zeta)
    w = 2.0 * np.pi * np.asarray(frequencies_hz, dtype=float)
    Z = (
        system.K[None, :, :]
        - (w**2)[:, None, None] * system.M[None, :, :]
        + 1j * w[:, None, None] * C[None, :, :]
    )
    for spring in system.series_springs:  # k in series with c: k·iωc/(k + iωc) in place of k
        k, d = spring.stiffness, spring.deflection
        Z = Z + (series_stiffness(k, spring.series, w) - k)[:, None, None] * np.outer(d, d)
    rhs = np.zeros((w.size, system.size, 1), dtype=complex)
    rhs[:, :, 0] = unit_torque(system, excitation)
    try:
        with blas_threads(system.size):
            return np.linalg.solve(Z, rhs)[:, :, 0].T
    except np.linalg.LinAlgError:
        raise ModelError(
            "the dynamic stiffness K − ω²M + iωC is singular on the grid (0 Hz on a free "
            "driveline, or an undamped mode); leave that frequency out"
        ) from None
