"""A steady-speed rattle run: integrate, take the metrics, and set the linear criterion beside them.

The linear criterion (Singh, Xie & Comparin 1989; :mod:`drivetrain_cli.analysis.rattle`) is the
ratio I·|θ̈_w|/T_d of a loose wheel's inertia torque to its drag torque at the firing order, from
the linear steady state of the same tangent model (every mesh in contact): > 1 predicts rattle.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import ResultTable, serializable
from .integrate import Excitation, TimeHistory, simulate
from .metrics import WheelRattle, wheel_dof, wheel_rattle
from .model import TimeModel

serializable(WheelRattle)


@serializable
@dataclass(frozen=True)
class RunMetrics:
    """The metrics of one steady run, without its history (what results keep and save).

    duration, settle : simulated and discarded time [s]; rpm : engine speed [rpm];
    real_time_factor : wall time / simulated time [-]. ratio : mesh → linear I·|θ̈|/T_d [-].
    """

    scenario: str
    integrator: str
    duration: float
    settle: float
    rpm: float
    real_time_factor: float
    wheels: tuple[WheelRattle, ...]
    ratio: dict[str, float]
    firing_order: float

    def impacts_per_cycle(self, wheel: WheelRattle) -> float:
        """Impacts on both flanks per firing cycle [-]."""
        f = self.firing_order * self.rpm / 60.0
        return (wheel.impacts_per_s + wheel.coast_impacts_per_s) / f

    @property
    def impacts_per_cycle_total(self) -> float:
        """Impacts per firing cycle of all wheels together [-]."""
        return sum(self.impacts_per_cycle(w) for w in self.wheels)

    def columns(self) -> dict[str, list[Any]]:
        """The tabular view (CSV and table), one row per backlash mesh, units in the names."""
        w = self.wheels
        return {
            "mesh": [r.mesh for r in w],
            "dof": [r.dof for r in w],
            "impacts_per_s": [r.impacts_per_s for r in w],
            "coast_impacts_per_s": [r.coast_impacts_per_s for r in w],
            "impacts_per_cycle": [self.impacts_per_cycle(r) for r in w],
            "impact_velocity_rms_m_s": [r.impact_velocity_rms for r in w],
            "impact_velocity_max_m_s": [r.impact_velocity_max for r in w],
            "contact_fraction": [r.contact_fraction for r in w],
            "back_flank_fraction": [r.back_flank_fraction for r in w],
            "free_fraction": [r.free_fraction for r in w],
            "mesh_force_std_n": [r.mesh_force_std for r in w],
            "linear_inertia_drag_ratio": [self.ratio.get(r.mesh, float("nan")) for r in w],
        }

    def table(self) -> ResultTable:
        """The main metrics as printed (the CSV and JSON hold them all)."""
        c = self.columns()
        view = {
            "mesh": c["mesh"],
            "wheel": c["dof"],
            "drive/s": [f"{v:.0f}" for v in c["impacts_per_s"]],
            "coast/s": [f"{v:.0f}" for v in c["coast_impacts_per_s"]],
            "/cycle": [f"{v:.1f}" for v in c["impacts_per_cycle"]],
            "v rms m/s": [f"{v:.3f}" for v in c["impact_velocity_rms_m_s"]],
            "contact": [f"{v:.2f}" for v in c["contact_fraction"]],
            "free": [f"{v:.2f}" for v in c["free_fraction"]],
            "F std N": [f"{v:.0f}" for v in c["mesh_force_std_n"]],
            "Iθ̈/T_d": [f"{v:.2f}" for v in c["linear_inertia_drag_ratio"]],
        }
        return ResultTable(f"rattle at {self.rpm:g} rpm (steady part)", view)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of issue 13: scenario, integrator, durations and the per-wheel metrics."""
        return {
            "scenario": self.scenario,
            "integrator": self.integrator,
            "duration_s": self.duration,
            "settle_s": self.settle,
            "rpm": self.rpm,
            "real_time_factor": self.real_time_factor,
            "wheels": [
                {
                    **r.to_dict(),
                    "impacts_per_cycle": self.impacts_per_cycle(r),
                    "linear_inertia_drag_ratio": self.ratio.get(r.mesh),
                }
                for r in self.wheels
            ],
        }


@dataclass(frozen=True)
class RattleRun:
    """One steady run: its history and its metrics."""

    scenario: str
    history: TimeHistory
    wheels: tuple[WheelRattle, ...]
    ratio: dict[str, float]
    firing_order: float

    @property
    def rpm(self) -> float:
        return self.history.excitation.rpm

    @property
    def metrics(self) -> RunMetrics:
        h = self.history
        return RunMetrics(
            self.scenario,
            h.integrator,
            h.duration,
            h.settle,
            self.rpm,
            h.real_time_factor,
            self.wheels,
            dict(self.ratio),
            self.firing_order,
        )

    def impacts_per_cycle(self, wheel: WheelRattle) -> float:
        """Impacts on both flanks per firing cycle [-]."""
        return self.metrics.impacts_per_cycle(wheel)

    def columns(self) -> dict[str, list[Any]]:
        """The tabular view (CSV and table), one row per backlash mesh, units in the names."""
        return self.metrics.columns()

    def to_dict(self) -> dict[str, Any]:
        """The JSON of issue 13: scenario, integrator, durations and the per-wheel metrics."""
        return self.metrics.to_dict()


def linear_ratio(model: TimeModel, ex: Excitation, firing_order: float) -> dict[str, float]:
    """Mesh → I·|θ̈_w|/T_d at the firing order, linear steady state, for meshes with drag."""
    system = model.system
    out: dict[str, float] = {}
    k = np.flatnonzero(np.isclose(ex.orders, firing_order))
    if k.size == 0:
        return out
    w = firing_order * ex.speed
    C = model.C + model.C_contact
    Z = model.K_tangent - w**2 * system.M + 1j * w * C
    H = np.linalg.solve(Z, system.selector(ex.at)) * ex.amplitudes[k[0]]
    wheels = dict(zip(model.names_w, model.drag.constant, strict=True))
    for name, ends in zip(model.names_b, model.ends_b, strict=True):
        dof = wheel_dof(ends, model.names_w)
        if dof in wheels and wheels[dof] > 0.0 and dof in system.dofs:
            j = system.dofs.index(dof)
            out[name] = float(system.M[j, j] * w**2 * abs(H[j]) / wheels[dof])
    return out


def rattle_run(
    model: TimeModel,
    ex: Excitation,
    scenario: str,
    firing_order: float,
    duration: float,
    settle: float,
    method: str = "RK45",
    rtol: float = 1e-6,
) -> RattleRun:
    """Integrate one steady scenario and take its rattle metrics."""
    history = simulate(model, ex, duration, settle, method=method, rtol=rtol)
    return RattleRun(
        scenario, history, wheel_rattle(history), linear_ratio(model, ex, firing_order),
        firing_order,
    )  # fmt: skip
