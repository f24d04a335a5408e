"""Design tuning with an objective (issue 23): minimise (or maximise) the peak of a frequency
response over a band, the config's checks as constraints, and the results object.

The peak of |H(ω)| over a band is a max of smooth functions, not smooth itself where two peaks
are equal (Den Hartog's equal-peaks optimum, Mechanical Vibrations, 4th ed. 1956, §3.3, is such
a point). Minimising it is done in epigraph form (Boyd & Vandenberghe, Convex Optimization
2004, §4.1.3): minimise t subject to |H(ω_i)|/H₀ ≤ t on a dense grid ω_i, each constraint
smooth, solved by SLSQP (Kraft 1988, scipy.optimize). The peak is then refined between the
grid points by a bounded scalar search.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .checks import CheckOutcome
from .results import ResultTable
from .tune import TuneSearch, normalised_margin, search_payload

Response = Callable[[np.ndarray], np.ndarray]  # unit design (p,) -> (f,) |H| on the grid


@dataclass(frozen=True)
class Minimum:
    """The optimiser's result in the unit box: ``u`` (p,) and the objective there."""

    u: np.ndarray
    value: float
    success: bool
    message: str


def epigraph_minimum(
    response: Response,
    constraints: Callable[[np.ndarray], np.ndarray] | None,
    start: np.ndarray,
    scale: float,
) -> Minimum:
    """min over u ∈ [0, 1]^p of max_i response(u)_i / scale, with constraints(u) ≥ 0, by SLSQP
    on (u, t): minimise t s.t. t − response(u)/scale ≥ 0 (module docstring)."""
    from scipy.optimize import minimize

    p = start.size
    cache: dict[bytes, np.ndarray] = {}

    def peaks(z: np.ndarray) -> np.ndarray:
        key = z[:p].tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = response(np.clip(z[:p], 0.0, 1.0)) / scale
        return cache[key]

    cons = [{"type": "ineq", "fun": lambda z: z[p] - peaks(z)}]
    if constraints is not None:
        cons.append({"type": "ineq", "fun": lambda z: constraints(np.clip(z[:p], 0.0, 1.0))})
    z0 = np.append(start, float(np.max(response(start)) / scale))
    res = minimize(
        lambda z: z[p],
        z0,
        jac=lambda z: np.eye(p + 1)[p],
        method="SLSQP",
        bounds=[(0.0, 1.0)] * p + [(None, None)],
        constraints=cons,
        options={"maxiter": 200, "ftol": 1e-12},
    )
    u = np.clip(res.x[:p], 0.0, 1.0)
    return Minimum(u, float(np.max(response(u))), bool(res.success), str(res.message))


def refined_peak(value_at: Callable[[float], float], grid: np.ndarray, values: np.ndarray):
    """(ω, |H|) of the highest peak between the grid points: a bounded Brent search of
    ``value_at`` [rad/s → |H|] on the two intervals around each grid maximum within 1 % of the
    highest (near-equal peaks swap order between the grid and the continuum)."""
    from scipy.optimize import minimize_scalar

    best = (float(grid[int(np.argmax(values))]), float(np.max(values)))
    for w in local_peaks(grid, values, best[1], rtol=1e-2):
        k = int(np.searchsorted(grid, w))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        res = minimize_scalar(lambda x: -value_at(x), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10 * hi})  # fmt: skip
        if -res.fun > best[1]:
            best = (float(res.x), float(-res.fun))
    return best


def local_peaks(grid: np.ndarray, values: np.ndarray, level: float, rtol: float = 1e-3):
    """Frequencies [rad/s] of the grid's local maxima within ``rtol`` of ``level``: the peaks
    that hold a min-max optimum (two at Den Hartog's equal peaks)."""
    inner = np.r_[False, (values[1:-1] >= values[:-2]) & (values[1:-1] >= values[2:]), False]
    edges = np.r_[values[0] >= values[1], np.zeros(values.size - 2, bool), values[-1] >= values[-2]]
    at = (inner | edges) & (values >= level * (1.0 - rtol))
    return tuple(float(w) for w in grid[at])


@dataclass(frozen=True, repr=False, eq=False)
class ObjectiveTuning(TuneSearch):
    """The optimum of a tuning run with an objective.

    name : the model. paths, low, high : the parameters and their bounds (SI). seed, samples :
    of the starting hypercube. quantity, response, excite, goal : the objective; band_hz : (2,)
    its band [Hz]. values : (p,) the optimum [SI]. objective : the peak there [rad/(N·m),
    (rad/s)/(N·m) or (rad/s²)/(N·m)]. peak_hz : where the peak is [Hz]. active_peaks_hz : the
    peaks within 0.1 % of it [Hz]. sensitivity_low, sensitivity_high : (p,) one-sided
    derivatives of the objective at the optimum, by a step down and up [objective unit per SI
    unit] (they differ at a kink of a min-max). active : the active constraints (checks within
    0.1 % of their limit, parameters at a bound). outcomes : the checks at the optimum.
    frequencies_hz, magnitude : (f,) the response at the optimum over the band (empty for a
    metric without a band). notes. aggregate : over the cases; cases, case_values : each
    case's label and value at the optimum [unit]; unit : the metric's; method : the search.
    """

    kind = "tune-objective"

    quantity: str
    response: str
    excite: str
    goal: str
    band_hz: np.ndarray
    values: np.ndarray
    objective: float
    peak_hz: float
    active_peaks_hz: tuple[float, ...]
    sensitivity_low: np.ndarray
    sensitivity_high: np.ndarray
    active: tuple[str, ...]
    outcomes: tuple[CheckOutcome, ...]
    frequencies_hz: np.ndarray
    magnitude: np.ndarray
    notes: tuple[str, ...] = ()
    aggregate: str = "worst"
    cases: tuple[str, ...] = ()
    case_values: tuple[float, ...] = ()
    unit: str = ""
    method: str = "SLSQP on the epigraph form"

    @property
    def optimum(self) -> dict[str, float]:
        """Path → value [SI] of the optimum."""
        return {p: float(v) for p, v in zip(self.paths, self.values, strict=True)}

    @property
    def sensitivity(self) -> np.ndarray:
        """(p,) the central derivative of the objective at the optimum [objective/SI unit]."""
        return 0.5 * (self.sensitivity_low + self.sensitivity_high)

    @property
    def normalised_sensitivity(self) -> np.ndarray:
        """(p,) (x/f)·∂f/∂x [-]: the % change of the objective per % of each parameter."""
        return self.sensitivity * self.values / self.objective

    @property
    def title(self) -> str:
        over = f" ({self.aggregate} of {len(self.cases)} cases)" if len(self.cases) > 1 else ""
        if self.band_hz.size:
            return (
                f"{self.name}: {self.goal} {self.quantity} of {self.response} over "
                f"{self.band_hz[0]:.4g}-{self.band_hz[1]:.4g} Hz{over}: {self.objective:.6g} at "
                f"{self.peak_hz:.4g} Hz"
            )
        return f"{self.name}: {self.goal} {self.quantity}{over}: {self.objective:.6g} {self.unit}"

    def columns(self) -> dict[str, Any]:
        """One row per parameter: bounds, optimum, sensitivities."""
        return {
            "parameter": list(self.paths),
            "low [SI]": list(self.low),
            "high [SI]": list(self.high),
            "optimum [SI]": list(self.values),
            "sensitivity [objective/SI]": list(self.sensitivity),
            "sensitivity down [objective/SI]": list(self.sensitivity_low),
            "sensitivity up [objective/SI]": list(self.sensitivity_high),
            "normalised sensitivity [-]": list(self.normalised_sensitivity),
        }

    def table(self) -> ResultTable:
        """The optimum, its sensitivities, each case's value (more than one), then the checks
        at it."""
        cases = self.cases if len(self.cases) > 1 else ()
        blank = [""] * (len(cases) + len(self.outcomes))
        view = {
            "parameter": [*self.paths, *cases, *(o.name for o in self.outcomes)],
            "value / margin": [f"{v:.6g}" for v in self.values]
            + [f"{v:.4g} {self.unit}" for v in self.case_values[: len(cases)]]
            + [f"{o.margin:.4g} {o.unit}" for o in self.outcomes],
            "d objective / d x": [f"{v:.4g}" for v in self.sensitivity] + blank,  # per SI unit
            "(x/f)·df/dx": [f"{v:.4g}" for v in self.normalised_sensitivity]
            + [""] * len(cases)
            + [f"{100 * normalised_margin(o):.1f} % of limit" for o in self.outcomes],
        }
        shown = ", ".join(self.active) or "none"
        return ResultTable(f"{self.title}; active: {shown}", view)

    def payload(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "optimum": self.optimum,
            "objective": self.objective,
            "quantity": self.quantity,
            "response": self.response,
            "excite": self.excite,
            "goal": self.goal,
            "band_hz": [float(v) for v in self.band_hz],
            "peak_hz": _finite(self.peak_hz),
            "active_peaks_hz": list(self.active_peaks_hz),
            "active_constraints": list(self.active),
            "sensitivity": dict(zip(self.paths, map(float, self.sensitivity), strict=True)),
            "normalised_sensitivity": dict(
                zip(self.paths, map(float, self.normalised_sensitivity), strict=True)
            ),
            **search_payload(self),
            "notes": list(self.notes),
            "aggregate": self.aggregate,
            "unit": self.unit,
            "method": self.method,
            "cases": [
                {"case": c, "value": _finite(v)}
                for c, v in zip(self.cases, self.case_values, strict=True)
            ],
        }

    def _figure(self) -> Any:
        from ..report.plots.tune import cases_figure, objective_figure

        if not self.magnitude.size:
            return cases_figure(self.cases, self.case_values, self.unit, self.title)
        return objective_figure(
            self.frequencies_hz, self.magnitude, self.peak_hz, self.objective, self.title
        )


def _finite(value: float) -> float | None:
    return value if np.isfinite(value) else None
