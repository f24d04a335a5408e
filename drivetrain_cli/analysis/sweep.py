"""Clutch stage and time-share sweep (paper Sec. 3.4, Fig 9, Table 6).

A multi-stage clutch damper that crosses between two stages under the pulsating torque is
modelled by one effective stiffness: if it spends the share x of the time in the softer stage,

    k_eff = x·k_soft + (1 − x)·k_stiff        [N·m/rad]

(the paper's reading: "the third stage can operate for x % of the time, and the fourth stage
operates for (100 − x) %"). For each stage alone and each share, the model is rebuilt with the
clutch at k_eff and solved. The clutch mode is the elastic mode whose description names the
clutch spring (the largest share of its strain energy sits in the clutch). The share that
reproduces a measured clutch-mode frequency is the root of f_clutch(x) − f_measured on [0, 1]
(Brent's method, scipy.optimize.brentq).

Alternative readings of "time share" (compliance, frequency or period averages) are computed by
:func:`share_readings` for the paper's discrepancy analysis.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model import Network, System, assemble
from ..model.variants import with_stiffness
from .modal import ModalResult, solve_modes

CLUTCH_GROUP = "clutch spring"


@dataclass(frozen=True)
class Stage:
    """A clutch stage: its label (e.g. '3') and stiffness [N·m/rad]."""

    label: str
    stiffness: float

    @property
    def symbol(self) -> str:
        """The stage's stiffness symbol: ``k_c3`` for a numbered stage (the paper's k_c3, Table 6),
        ``k_c[idle]`` for a named one."""
        return f"k_c{self.label}" if self.label.isdigit() else f"k_c[{self.label}]"


@dataclass(frozen=True)
class SweepRow:
    """One column of Table 6: a stage alone (share 1 or 0) or a time share.

    share : fraction of time in the softer stage [-]. stiffness : k_eff [N·m/rad].
    frequencies_hz : (n,) all natural frequencies, ascending [Hz]. clutch_mode : index into them.
    """

    label: str
    share: float
    stiffness: float
    frequencies_hz: np.ndarray
    descriptions: tuple[str, ...]
    clutch_mode: int

    @property
    def clutch_hz(self) -> float:
        return float(self.frequencies_hz[self.clutch_mode])


@dataclass(frozen=True)
class ClutchSweep:
    """Rows of Table 6, the clutch-mode curve over the share, and the share matching a measurement.

    curve_shares, curve_hz : (p,) the clutch-mode frequency [Hz] against the share [-].
    matching_share : root of f_clutch(x) = measured_hz in [0, 1], None if the measurement is
    outside the range the two stages span. matching_stiffness : k_eff there [N·m/rad].
    """

    soft: Stage
    stiff: Stage
    rows: tuple[SweepRow, ...]
    curve_shares: np.ndarray
    curve_hz: np.ndarray
    measured_hz: float | None
    matching_share: float | None
    matching_stiffness: float | None
    reduced: bool


def effective_stiffness(k_soft: float, k_stiff: float, share: float) -> float:
    """k_eff = x·k_soft + (1 − x)·k_stiff [N·m/rad] for the time share x in the softer stage."""
    return share * k_soft + (1.0 - share) * k_stiff


def clutch_mode(modal: ModalResult, group: str = CLUTCH_GROUP) -> int:
    """Index of the clutch mode: among elastic modes whose description names ``group``, the one
    with the largest share of strain energy in that spring group."""
    fractions = modal.energy_fractions()
    in_group = [i for i, s in enumerate(modal.system.springs) if s.group == group]
    candidates = [
        k for k in range(modal.n_rigid, len(modal.omega)) if group in modal.descriptions[k]
    ]
    if not in_group or not candidates:
        raise ModelError(f"no mode of {modal.system.name!r} is described as {group!r}")
    share = fractions[in_group].sum(axis=0)
    return max(candidates, key=lambda k: share[k])


def model_solver(reduced: bool) -> Callable[[Network], System]:
    """Network -> System: assembly, followed by the default reduction when ``reduced``."""
    if not reduced:
        return assemble
    from .reduction import reduce_network

    return lambda network: reduce_network(network).reduced


def _row(
    network: Network, solve: Callable[[Network], System], label: str, share: float, k: float
) -> SweepRow:
    modal = solve_modes(solve(with_stiffness(network, CLUTCH_GROUP, k)))
    return SweepRow(label, share, k, modal.frequencies_hz, modal.descriptions, clutch_mode(modal))


def clutch_sweep(
    network: Network,
    first: Stage,
    second: Stage,
    shares: Sequence[float],
    labels: Sequence[str] | None = None,
    measured_hz: float | None = None,
    reduced: bool = True,
    curve_points: int = 41,
) -> ClutchSweep:
    """Table 6: each stage alone, then each time share ``shares`` (fractions in the softer stage).

    first, second : the two stages, in the order the table names them (k_c3, k_c4).
    labels : one label per share (default 'x:1-x' in percent).
    """
    if first.stiffness == second.stiffness:
        raise ModelError("the two clutch stages have the same stiffness; nothing to sweep")
    for x in shares:
        if not 0.0 <= x <= 1.0:
            raise ModelError(f"time share {x} is outside [0, 1]")
    soft, stiff = sorted((first, second), key=lambda s: s.stiffness)
    solve = model_solver(reduced)
    rows = [
        _row(network, solve, s.symbol, 1.0 if s is soft else 0.0, s.stiffness)
        for s in (first, second)
    ]
    names = labels or [f"{100 * x:g}:{100 * (1 - x):g}" for x in shares]
    for x, name in zip(shares, names, strict=True):
        k = effective_stiffness(soft.stiffness, stiff.stiffness, x)
        rows.append(_row(network, solve, name, x, k))

    def clutch_hz(x: float) -> float:
        k = effective_stiffness(soft.stiffness, stiff.stiffness, x)
        return _row(network, solve, "", x, k).clutch_hz

    curve_shares = np.linspace(0.0, 1.0, curve_points)
    curve_hz = np.array([clutch_hz(x) for x in curve_shares])
    share = None
    if measured_hz is not None:
        share = matching_share(clutch_hz, measured_hz)
    k_match = None if share is None else effective_stiffness(soft.stiffness, stiff.stiffness, share)
    return ClutchSweep(
        soft, stiff, tuple(rows), curve_shares, curve_hz, measured_hz, share, k_match, reduced
    )


def matching_share(clutch_hz: Callable[[float], float], measured_hz: float) -> float | None:
    """Root x in [0, 1] of clutch_hz(x) = measured_hz (scipy.optimize.brentq), None if none."""
    from scipy.optimize import brentq

    low, high = clutch_hz(0.0) - measured_hz, clutch_hz(1.0) - measured_hz
    if low == 0.0:
        return 0.0
    if high == 0.0:
        return 1.0
    if np.sign(low) == np.sign(high):
        return None
    return float(brentq(lambda x: clutch_hz(x) - measured_hz, 0.0, 1.0, xtol=1e-12, rtol=1e-12))


@dataclass(frozen=True)
class ShareReading:
    """The clutch-mode frequency [Hz] for one time share under one reading of 'time share'."""

    reading: str
    share: float
    stiffness: float | None
    clutch_hz: float


def share_readings(
    network: Network, soft: Stage, stiff: Stage, shares: Sequence[float]
) -> tuple[ShareReading, ...]:
    """Table 6's shares read four ways, on the reduced and the full model.

    * stiffness average (the paper's): k = x·k_soft + (1 − x)·k_stiff;
    * compliance average (springs in series over time): 1/k = x/k_soft + (1 − x)/k_stiff;
    * frequency average: f = x·f_soft + (1 − x)·f_stiff;
    * period average: 1/f = x/f_soft + (1 − x)/f_stiff.
    """
    out: list[ShareReading] = []
    for reduced, model in ((True, "reduced"), (False, "full")):
        solve = model_solver(reduced)

        def f_at(k: float, solve: Callable[[Network], System] = solve) -> float:
            return _row(network, solve, "", 0.0, k).clutch_hz

        f_soft, f_stiff = f_at(soft.stiffness), f_at(stiff.stiffness)
        for x in shares:
            k_avg = effective_stiffness(soft.stiffness, stiff.stiffness, x)
            k_ser = 1.0 / (x / soft.stiffness + (1.0 - x) / stiff.stiffness)
            out += [
                ShareReading(f"stiffness average, {model}", x, k_avg, f_at(k_avg)),
                ShareReading(f"compliance average, {model}", x, k_ser, f_at(k_ser)),
                ShareReading(
                    f"frequency average, {model}", x, None, x * f_soft + (1.0 - x) * f_stiff
                ),
                ShareReading(
                    f"period average, {model}", x, None, 1.0 / (x / f_soft + (1.0 - x) / f_stiff)
                ),
            ]
    return tuple(out)


def stiffness_for(
    network: Network,
    target_hz: float,
    low: float,
    high: float,
    reduced: bool,
    group: str = CLUTCH_GROUP,
) -> float:
    """Stiffness [N·m/rad] in [low, high] of the shafts in ``group`` that puts the mode named
    after ``group`` (see :func:`clutch_mode`) at ``target_hz`` (scipy.optimize.brentq)."""
    from scipy.optimize import brentq

    solve = model_solver(reduced)

    def error(k: float) -> float:
        modal = solve_modes(solve(with_stiffness(network, group, k)))
        return float(modal.frequencies_hz[clutch_mode(modal, group)]) - target_hz

    e_low, e_high = error(low), error(high)
    if e_low == 0.0:
        return float(low)
    if e_high == 0.0:
        return float(high)
    if (e_low > 0.0) == (e_high > 0.0):
        raise ModelError(
            f"no stiffness in [{low:g}, {high:g}] N·m/rad puts the {group} mode at {target_hz:g} "
            f"Hz (it spans {e_low + target_hz:.4g}-{e_high + target_hz:.4g} Hz there)"
        )
    return float(brentq(error, low, high, xtol=1e-10, rtol=1e-12))
