"""Monte Carlo spread of the natural frequencies under manufacturing tolerances.

Each toleranced parameter is drawn independently, normal N(p₀, σ²) or uniform on [p₀ − a, p₀ + a],
from one seeded generator (numpy's PCG64), so a seed gives the same samples on every machine.
The samples are solved by the batched solver and each mode is paired by MAC with the nominal
design's shapes. For a small relative spread the first-order (delta-method) result is
σ_f/f = √(Σ (e_j·σ_j/p_j)²) with e_j the elasticities (p/f)·∂f/∂p; for one spring, e = ½ and
σ_f/f = ½·σ_k/k (Papoulis, Probability, Random Variables and Stochastic Processes, §5-4).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

DISTRIBUTIONS = ("normal", "uniform")


def draw(
    nominal: Sequence[float],
    kinds: Sequence[str],
    widths: Sequence[float],
    samples: int,
    seed: int,
) -> np.ndarray:
    """(samples, P) parameter values: normal with σ = width, or uniform ± width, around nominal."""
    rng = np.random.default_rng(seed)
    columns = []
    for p0, kind, width in zip(nominal, kinds, widths, strict=True):
        if kind == "normal":
            columns.append(rng.normal(p0, width, samples))
        elif kind == "uniform":
            columns.append(rng.uniform(p0 - width, p0 + width, samples))
        else:
            raise ModelError(f"unknown distribution {kind!r}; allowed: {', '.join(DISTRIBUTIONS)}")
    values = np.column_stack(columns)
    bad = np.flatnonzero(np.any(values <= 0.0, axis=0))
    if bad.size:
        j = int(bad[0])
        raise ModelError(
            f"parameter {j + 1}: the spread {widths[j]:g} around {nominal[j]:g} draws values <= 0; "
            "give a smaller spread"
        )
    return values


@dataclass(frozen=True)
class ModeSpread:
    """Statistics of one mode's frequency [Hz] over the samples.

    p_meets : share of samples whose critical speed with the order lies in the rpm range [-].
    counts, edges : histogram (bins,) and (bins + 1,) [Hz].
    """

    nominal_hz: float
    mean_hz: float
    std_hz: float
    q01_hz: float
    q99_hz: float
    p_meets: float | None
    counts: np.ndarray
    edges: np.ndarray


def spread(
    freqs: np.ndarray,
    nominal_hz: np.ndarray,
    order: float | None = None,
    rpm_range: tuple[float, float] | None = None,
    bins: int = 30,
) -> tuple[ModeSpread, ...]:
    """Per column of ``freqs`` (N, m) [Hz]: mean, σ (N − 1), 1 %/99 % quantiles, histogram, and
    the probability that order ``order`` meets the mode inside ``rpm_range`` (N = 60·f/order)."""
    out = []
    for k in range(freqs.shape[1]):
        f = freqs[:, k]
        lo, hi = float(f.min()), float(f.max())
        if hi - lo <= 1e-9 * max(abs(hi), 1.0):  # a mode the tolerances do not move
            lo, hi = lo - 1e-9 * max(abs(lo), 1.0), hi + 1e-9 * max(abs(hi), 1.0)
        counts, edges = np.histogram(f, bins=bins, range=(lo, hi))
        p = None
        if order is not None and rpm_range is not None:
            rpm = 60.0 * f / order
            p = float(np.mean((rpm >= rpm_range[0]) & (rpm <= rpm_range[1])))
        q01, q99 = np.quantile(f, [0.01, 0.99])
        out.append(
            ModeSpread(
                float(nominal_hz[k]),
                float(f.mean()),
                float(f.std(ddof=1)) if f.size > 1 else 0.0,
                float(q01),
                float(q99),
                p,
                counts,
                edges,
            )
        )
    return tuple(out)


def mode_frequency_failures(
    freqs: np.ndarray, k: int, below: float | None = None, above: float | None = None
) -> np.ndarray:
    """(N,) True where mode ``k`` of the samples ``freqs`` (N, n) [Hz] fails a mode-frequency
    check: above ``below`` or below ``above`` (a frequency exactly at a limit passes, as in
    :func:`..checks.mode_frequency`). Column k follows the nominal mode k (MAC-paired)."""
    f = freqs[:, k]
    fail = np.zeros(f.shape, dtype=bool)
    if below is not None:
        fail |= f > below
    if above is not None:
        fail |= f < above
    return fail


def order_clearance_failures(freqs: np.ndarray, n_rigid: int, lo: float, hi: float) -> np.ndarray:
    """(N,) True where any elastic frequency of a sample lies strictly inside the order band
    [lo, hi] [Hz] (:func:`..checks.order_clearance` passes a mode exactly on an edge)."""
    f = freqs[:, n_rigid:]
    return np.any((f > lo) & (f < hi), axis=1)


@dataclass(frozen=True)
class CheckRate:
    """Share of the samples that fail one check [-], or why it is not evaluated per sample."""

    name: str
    kind: str
    failure_rate: float | None
    failures: int
    note: str = ""

    def to_dict(self) -> dict[str, object]:
        return {
            "name": self.name,
            "type": self.kind,
            "evaluated": self.failure_rate is not None,
            "failure_rate": self.failure_rate,
            "failures": self.failures,
            "note": self.note,
        }
