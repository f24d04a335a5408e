"""The Pareto front of two ``tune`` objectives (issue 23): every candidate of the search, the
non-dominated ones among those that pass the checks, and the compromise design chosen on the
front (:mod:`.tune_metrics`: dominance and the choice, with their sources)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .checks import CheckOutcome
from .results import ResultTable
from .tune import TuneSearch, search_payload


@dataclass(frozen=True, repr=False, eq=False)
class ParetoTuning(TuneSearch):
    """The candidates of a two-objective tuning run and their Pareto front.

    name : the model. paths, low, high : the parameters and their bounds (SI). seed, samples :
    of the hypercube. quantities, goals, units : (2,) each objective's metric (with what it
    reads: 'peak_receptance of absorber − host'), goal and unit.
    values : (c, p) each candidate [SI]. objectives : (c, 2) its objectives [their units].
    feasible : (c,) whether it passes the linear checks. front : (c,) whether it is on the
    Pareto front. chosen : the index of the compromise design. outcomes : the checks at it.
    notes.
    """

    kind = "tune-pareto"

    quantities: tuple[str, str]
    goals: tuple[str, str]
    units: tuple[str, str]
    values: np.ndarray
    objectives: np.ndarray
    feasible: np.ndarray
    front: np.ndarray
    chosen: int
    outcomes: tuple[CheckOutcome, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def optimum(self) -> dict[str, float]:
        """Path → value [SI] of the chosen design."""
        return {p: float(v) for p, v in zip(self.paths, self.values[self.chosen], strict=True)}

    @property
    def front_order(self) -> np.ndarray:
        """Indices of the front's designs, by their first objective."""
        on = np.flatnonzero(self.front)
        return on[np.argsort(self.objectives[on, 0], kind="stable")]

    @property
    def title(self) -> str:
        a, b = self.objectives[self.chosen]
        return (
            f"{self.name}: {int(self.front.sum())} of {len(self.values)} designs on the Pareto "
            f"front of {self.quantities[0]} and {self.quantities[1]}; chosen: {a:.4g} "
            f"{self.units[0]}, {b:.4g} {self.units[1]}"
        )

    def columns(self) -> dict[str, Any]:
        """One row per candidate: the parameters, both objectives, feasible, front, chosen."""
        out: dict[str, Any] = {p: list(self.values[:, k]) for k, p in enumerate(self.paths)}
        for k, (q, u) in enumerate(zip(self.quantities, self.units, strict=True)):
            out[f"{q} [{u}]"] = list(self.objectives[:, k])
        out["passes_checks"] = [bool(v) for v in self.feasible]
        out["on_front"] = [bool(v) for v in self.front]
        out["chosen"] = [k == self.chosen for k in range(len(self.values))]
        return out

    def table(self) -> ResultTable:
        """The front's designs, by the first objective; the chosen one marked."""
        order = self.front_order
        view: dict[str, Any] = {
            p: [f"{self.values[k, j]:.6g}" for k in order] for j, p in enumerate(self.paths)
        }
        for j, (q, u) in enumerate(zip(self.quantities, self.units, strict=True)):
            view[f"{q} [{u}]"] = [f"{self.objectives[k, j]:.6g}" for k in order]
        view["chosen"] = ["*" if k == self.chosen else "" for k in order]
        return ResultTable(self.title, view)

    def payload(self) -> dict[str, Any]:
        def design(k: int) -> dict[str, Any]:
            return {
                "values": dict(zip(self.paths, map(float, self.values[k]), strict=True)),
                "objectives": [_finite(v) for v in self.objectives[k]],
            }

        return {
            "name": self.name,
            "optimum": self.optimum,
            "objective": design(self.chosen)["objectives"],
            "quantities": list(self.quantities),
            "goals": list(self.goals),
            "units": list(self.units),
            "choice": "compromise: nearest the ideal point, each objective scaled to [0, 1] "
            "over the front (Zeleny 1973)",
            "front": [design(int(k)) for k in self.front_order],
            **search_payload(self),
            "candidates": [
                {
                    **design(k),
                    "passes_checks": bool(self.feasible[k]),
                    "on_front": bool(self.front[k]),
                }
                for k in range(len(self.values))
            ],
            "notes": list(self.notes),
        }

    def _figure(self) -> Any:
        from ..report.plots.tune import pareto_figure

        labels = tuple(f"{q} [{u}]" for q, u in zip(self.quantities, self.units, strict=True))
        return pareto_figure(
            self.objectives, self.feasible, self.front, self.chosen, labels, self.title
        )


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None
