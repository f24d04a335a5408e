"""Design tuning (issue 23): the candidate designs of a bounded search, each check's normalised
margin on each, and the design with the most margin.

A check's margin m (:mod:`.checks`, > 0 when it passes) is normalised by its limit L,
μ = m/|L| [-] (a fraction of the limit: 0.1 is 10 % inside it), so that checks in Hz and in
transmissibility weigh alike. A design's objective is its least normalised margin over every
check and gear, min_i μ_i; the best design maximises it (a max-min design: Bandler &
Charalambous, "Practical least pth optimization of networks", IEEE Trans. MTT 20, 1972; the
passing designs are those with min_i μ_i ≥ 0). A check that cannot be evaluated on a design has
μ = −inf there.

The candidates are a Latin hypercube of the bounds (McKay, Beckman & Conover, Technometrics 21,
1979; scipy.stats.qmc), seeded, then a second hypercube in the box of a quarter of each range
around the first round's best: deterministic, and cheap (the checks are linear analyses).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .checks import CheckOutcome
from .results import Results, ResultTable


def search_payload(result: Any) -> dict[str, Any]:
    """The JSON fields every tune result has: the bounds of its parameters, its seed and
    samples, and the margin of each check at the best design."""
    return {
        "bounds": {
            p: [float(a), float(b)]
            for p, a, b in zip(result.paths, result.low, result.high, strict=True)
        },
        "seed": result.seed,
        "samples": result.samples,
        "margins": [
            {**o.as_dict(), "normalised_margin": _finite(normalised_margin(o))}
            for o in result.outcomes
        ],
    }


def normalised_margin(outcome: CheckOutcome) -> float:
    """μ = margin/|limit| [-] of one outcome (the margin itself for a zero or missing limit;
    −inf for a check that could not be evaluated)."""
    if outcome.status == "error" or np.isnan(outcome.margin):
        return float("-inf")
    limit = abs(outcome.limit)
    if not np.isfinite(limit) or limit == 0.0:
        return float(outcome.margin)
    return float(outcome.margin / limit)


def hypercube(low: np.ndarray, high: np.ndarray, n: int, seed: int) -> np.ndarray:
    """(n, p) a Latin hypercube sample of the box [low, high] (p,), seeded."""
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=low.size, seed=np.random.default_rng(seed)).random(n)
    return low + unit * (high - low)


def shrunk_box(
    low: np.ndarray, high: np.ndarray, centre: np.ndarray, fraction: float = 0.25
) -> tuple[np.ndarray, np.ndarray]:
    """The box of ±``fraction``/2 of each range around ``centre``, inside [low, high]."""
    half = 0.5 * fraction * (high - low)
    return np.maximum(low, centre - half), np.minimum(high, centre + half)


@dataclass(frozen=True, repr=False, eq=False)
class TuneSearch(Results):
    """The fields every tune result has (:func:`search_payload`). name : the model. paths,
    low, high : the parameters and their bounds (SI). seed, samples : of the search."""

    name: str
    paths: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray
    seed: int
    samples: int


@dataclass(frozen=True, repr=False, eq=False)
class DesignTuning(TuneSearch):
    """The candidates of a tuning run and the best of them.

    name : the model. paths, low, high : the parameters and their bounds (SI). seed, samples :
    of the search. values : (c, p) each candidate [SI]. checks : the check labels (one per
    check and gear). margins : (c, m) normalised margins μ [-] (nested tuples: a check without
    modes has μ = +inf, one that fails to evaluate −inf). best : index of the best
    candidate. outcomes : the checks of the best design, as ``check`` reports them. full :
    (c,) whether each candidate had every check evaluated (the time-domain checks run only on
    the finalists; a NaN margin is a check not run). notes : what the search found to say.
    """

    kind = "tune"

    values: np.ndarray
    checks: tuple[str, ...]
    margins: tuple[tuple[float, ...], ...]
    best: int
    outcomes: tuple[CheckOutcome, ...]
    full: tuple[bool, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def margin_matrix(self) -> np.ndarray:
        """(c, m) the normalised margins μ [-]."""
        return np.array(self.margins, dtype=float).reshape(len(self.values), len(self.checks))

    @property
    def objectives(self) -> np.ndarray:
        """(c,) the least normalised margin of each candidate over its checks evaluated [-]."""
        return np.nanmin(self.margin_matrix, axis=1)

    @property
    def every_check(self) -> tuple[bool, ...]:
        """(c,) whether each candidate had every check evaluated."""
        return self.full or (True,) * len(self.values)

    @property
    def optimum(self) -> dict[str, float]:
        """Path → value [SI] of the best design."""
        return {p: float(v) for p, v in zip(self.paths, self.values[self.best], strict=True)}

    @property
    def title(self) -> str:
        mu = float(self.objectives[self.best])
        return (
            f"{self.name}: best of {len(self.values)} designs, least margin {100 * mu:.1f} % "
            f"of its limit"
        )

    def columns(self) -> dict[str, Any]:
        """One row per candidate: the parameters, the objective, whether it passes, the best."""
        out: dict[str, Any] = {p: list(self.values[:, k]) for k, p in enumerate(self.paths)}
        out["least_normalised_margin"] = list(self.objectives)
        out["passes"] = [bool(v >= 0.0) for v in self.objectives]
        out["best"] = [k == self.best for k in range(len(self.values))]
        return out

    def table(self) -> ResultTable:
        """The best design's checks with their margins."""
        view = {
            "check": [o.name for o in self.outcomes],
            "gear": [o.gear or "" for o in self.outcomes],
            "status": [o.status for o in self.outcomes],
            "margin": [f"{o.margin:.4g} {o.unit}" for o in self.outcomes],
            "margin/limit": [f"{100 * normalised_margin(o):.1f} %" for o in self.outcomes],
        }
        design = ", ".join(f"{p} = {v:.6g}" for p, v in self.optimum.items())
        return ResultTable(f"{self.title}: {design}", view)

    def payload(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "optimum": self.optimum,
            "objective": _finite(float(self.objectives[self.best])),
            **search_payload(self),
            "checks": list(self.checks),
            "notes": list(self.notes),
            "candidates": [
                {
                    "values": dict(zip(self.paths, map(float, row), strict=True)),
                    "objective": _finite(float(mu)),
                    "every_check": bool(full),
                    "normalised_margins": [_finite(float(m)) for m in margins],
                }
                for row, mu, margins, full in zip(
                    self.values, self.objectives, self.margin_matrix, self.every_check, strict=True
                )
            ],
        }

    def _figure(self) -> Any:
        from ..report.plots.tune import tune_figure

        return tune_figure(self.values, self.objectives, self.paths, self.best, self.title)


def _finite(value: float) -> float | None:
    return value if np.isfinite(value) else None
