"""The results of a branch search in the time domain (``simulate --sweep`` / ``--starts``):
every distinct steady state found at each speed (:mod:`.branches` says how runs are grouped).

Amplitudes are 0-peak [rad] of the response harmonic (the forcing's in a frequency sweep, the
firing order's or the sources' strongest order's in an rpm sweep), every DOF, as ``nlfrf``
reports them; impacts per period count both flanks of every backlash mesh over one base period.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import Results, ResultTable, serializable
from .branches import SETTLED, Found

TWO_PI = 2.0 * np.pi


@serializable
@dataclass(frozen=True)
class SteadyState:
    """One distinct steady state at one speed: amplitude (n,) [rad, 0-peak] and, per backlash
    mesh, impacts per second (b,) [1/s] and contact fraction (b,) [-], of the first run that
    found it; the largest period residual of its runs [-]; and who found it (``up``, ``down``,
    ``linear``, ``random j``)."""

    amplitude: np.ndarray
    impacts_per_s: np.ndarray
    contact_fraction: np.ndarray
    residual: float
    found_by: tuple[str, ...]


def state_of(group: Sequence[Found]) -> SteadyState:
    """The state a group of runs found (:func:`.branches.distinct`): its first run's numbers,
    the group's largest residual, every run's finder."""
    first = group[0]
    return SteadyState(
        first.amplitude, first.impacts_per_s, first.contact_fraction,
        max(f.residual for f in group), tuple(f.found_by for f in group),
    )  # fmt: skip


@serializable
@dataclass(frozen=True)
class SpeedStates:
    """The states at one speed: base frequency ω [rad/s], engine speed [rpm] (NaN in a
    frequency sweep), states in order of rising largest amplitude."""

    omega: float
    rpm: float
    states: tuple[SteadyState, ...]


@dataclass(frozen=True, repr=False, eq=False)
class SteadyStates(Results):
    """Every distinct steady state per speed of one model (``drivetrain simulate --sweep``).

    model : name. dofs, meshes : DOF and backlash mesh names. scenario : the simulate
    scenario. sweep : none, up, down or both. starts : fresh runs per speed. seed : of the
    random starts. tolerance : relative amplitude difference that makes states distinct [-].
    response_harmonic : k of the base frequency. base_order : the base in orders [per rev]
    (None: a frequency sweep). duration, settle : per run before rounding to whole periods [s].
    """

    kind = "simulate-states"

    model: str
    dofs: tuple[str, ...]
    meshes: tuple[str, ...]
    scenario: str
    sweep: str
    starts: int
    seed: int
    tolerance: float
    response_harmonic: int
    base_order: float | None
    duration: float
    settle: float
    speeds: tuple[SpeedStates, ...]
    notes: tuple[str, ...] = ()

    def hz(self, omega: float) -> float:
        """Frequency [Hz] of the response harmonic at base frequency ω [rad/s]."""
        return float(omega) * self.response_harmonic / TWO_PI

    @property
    def counts(self) -> np.ndarray:
        """(s,) the number of distinct states at each speed."""
        return np.array([len(s.states) for s in self.speeds])

    @property
    def title(self) -> str:
        runs = {
            "none": "",
            "up": "an up sweep",
            "down": "a down sweep",
            "both": "up and down sweeps",
        }
        how = [runs[self.sweep]] if self.sweep != "none" else []
        how += [f"{self.starts} start(s) per speed"] if self.starts else []
        return f"{self.model}: steady states found by {' and '.join(how)}"

    def _where(self, s: SpeedStates) -> dict[str, float]:
        out = {"frequency_hz": self.hz(s.omega), "omega_rad_s": float(s.omega)}
        return out | ({} if self.base_order is None else {"rpm": float(s.rpm)})

    def columns(self) -> dict[str, list[Any]]:
        """One row per state and speed: where, the state's number and count, every DOF's
        amplitude, every mesh's impacts per period and contact fraction, residual, finders."""
        cols: dict[str, list[Any]] = {}
        for s in self.speeds:
            T = TWO_PI / s.omega
            for i, st in enumerate(s.states):
                row: dict[str, Any] = {**self._where(s), "state": i, "states": len(s.states)}
                row |= {
                    f"amplitude_{d}_rad": float(a)
                    for d, a in zip(self.dofs, st.amplitude, strict=True)
                }
                for m, n, c in zip(self.meshes, st.impacts_per_s, st.contact_fraction, strict=True):
                    row[f"impacts_per_period_{m}"] = float(n) * T
                    row[f"contact_fraction_{m}"] = float(c)
                row |= {"residual": st.residual, "found_by": " ".join(st.found_by)}
                for k, v in row.items():
                    cols.setdefault(k, []).append(v)
        return cols

    def table(self) -> ResultTable:
        """Per speed and state: the count, the largest amplitude and its DOF, impacts per
        period (all meshes), the least contact fraction, residual and finders."""
        view: dict[str, list[str]] = {}
        where = "rpm" if self.base_order is not None else "Hz"
        for s in self.speeds:
            T = TWO_PI / s.omega
            for i, st in enumerate(s.states):
                j = int(np.argmax(st.amplitude))
                x = s.rpm if self.base_order is not None else self.hz(s.omega)
                row = {
                    where: f"{x:.6g}" if i == 0 else "",
                    "states": f"{len(s.states)}" if i == 0 else "",
                    "state": f"{i}",
                    "amplitude rad": f"{st.amplitude[j]:.5g} ({self.dofs[j]})",
                    "impacts /period": f"{float(st.impacts_per_s.sum()) * T:.2f}",
                    "contact": f"{st.contact_fraction.min():.2f}"
                    if st.contact_fraction.size
                    else "-",
                    "residual": f"{st.residual:.1e}" + ("" if st.residual < SETTLED else " !"),
                    "found by": ", ".join(st.found_by),
                }
                for k, v in row.items():
                    view.setdefault(k, []).append(v)
        notes = (
            f"states are distinct when their amplitude vectors differ by more than "
            f"{self.tolerance:g} of the larger; amplitude: 0-peak of harmonic "
            f"{self.response_harmonic} of the base; residual: change over the last period "
            f"(! above {SETTLED:g}: not settled)",
            *self.notes,
        )
        return ResultTable(self.title, view, notes=notes)

    def payload(self) -> dict[str, Any]:
        speeds = []
        for s in self.speeds:
            T = TWO_PI / s.omega
            states = [
                {
                    "amplitude": dict(zip(self.dofs, st.amplitude.tolist(), strict=True)),
                    "impacts_per_period": dict(
                        zip(self.meshes, (st.impacts_per_s * T).tolist(), strict=True)
                    ),
                    "impacts_per_s": dict(zip(self.meshes, st.impacts_per_s.tolist(), strict=True)),
                    "contact_fraction": dict(
                        zip(self.meshes, st.contact_fraction.tolist(), strict=True)
                    ),
                    "residual": st.residual,
                    "settled": bool(st.residual < SETTLED),
                    "found_by": list(st.found_by),
                }
                for st in s.states
            ]
            speeds.append({**self._where(s), "count": len(states), "states": states})
        return {
            "model": self.model,
            "scenario": self.scenario,
            "sweep": self.sweep,
            "starts": self.starts,
            "seed": self.seed,
            "tolerance": self.tolerance,
            "response_harmonic": self.response_harmonic,
            "base_order": self.base_order,
            "duration_s": self.duration,
            "settle_s": self.settle,
            "amplitude_unit": "rad, 0-peak",
            "speeds": speeds,
            "notes": list(self.notes),
        }

    def _figure(self, ax: Any = None) -> Any:
        from ...report.plots.steady_states import steady_states_figure

        return steady_states_figure(self, ax)
