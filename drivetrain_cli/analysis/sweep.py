"""Clutch stage and time-share sweep (paper Sec. 3.4, Fig 9, Table 6).

A multi-stage clutch damper that crosses between two stages under the pulsating torque is
modelled by one effective stiffness: if it spends the share x of the time in the softer stage,

    k_eff = x·k_soft + (1 − x)·k_stiff        [N·m/rad]

(the paper's reading: "the third stage can operate for x % of the time, and the fourth stage
operates for (100 − x) %"). For each stage alone and each share, the model is rebuilt with the
clutch at k_eff and solved. The clutch mode is the mode of kind ``clutch`` (the largest share of
its strain energy sits in the clutch's spring group) where it is unique, and is followed from
there across the shares by MAC, so that the curve stays on one mode where two modes veer. The
share that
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
from ..model.variants import clutch_of, with_coupling_stiffness, with_stiffness
from .clutch import clutch_mode, nearest_mode, spring_mode, track_selected_mode, weighted_shapes
from .describe import CLUTCH, group_kind
from .modal import ModalResult, solve_modes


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
    frequencies_hz : (n,) all natural frequencies, ascending [Hz]. clutch_mode : index of the
    tracked clutch mode into them. veering : the tracked mode veers at this share.
    """

    label: str
    share: float
    stiffness: float
    frequencies_hz: np.ndarray
    descriptions: tuple[str, ...]
    clutch_mode: int
    veering: bool

    @property
    def clutch_hz(self) -> float:
        return float(self.frequencies_hz[self.clutch_mode])


@dataclass(frozen=True)
class ClutchSweep:
    """Rows of Table 6, the clutch-mode curve over the share, and the share matching a measurement.

    curve_shares, curve_hz : (p,) the clutch-mode frequency [Hz] against the share [-], the mode
    tracked from step to step by MAC (:func:`~.clutch.track_selected_mode`); the grid holds every
    row's share. curve_mac : (p,) MAC of the tracked shape with its neighbour towards the anchor.
    curve_veering : (p,) True where the tracked mode veers (MAC below
    :data:`~.mac.VEERING_MAC`, or its dominant spring group changes).
    matching_share : root of f_clutch(x) = measured_hz in [0, 1], None if the measurement is
    outside the range the two stages span. matching_stiffness : k_eff there [N·m/rad].
    """

    soft: Stage
    stiff: Stage
    rows: tuple[SweepRow, ...]
    curve_shares: np.ndarray
    curve_hz: np.ndarray
    curve_mac: np.ndarray
    curve_veering: np.ndarray
    measured_hz: float | None
    matching_share: float | None
    matching_stiffness: float | None
    reduced: bool

    @property
    def veering_shares(self) -> np.ndarray:
        """Shares [-] where the tracked clutch mode veers."""
        return self.curve_shares[self.curve_veering]


def effective_stiffness(k_soft: float, k_stiff: float, share: float) -> float:
    """k_eff = x·k_soft + (1 − x)·k_stiff [N·m/rad] for the time share x in the softer stage."""
    return share * k_soft + (1.0 - share) * k_stiff


def model_solver(reduced: bool) -> Callable[[Network], System]:
    """Network -> System: assembly, followed by the default reduction when ``reduced``."""
    if not reduced:
        return assemble
    from .reduction import reduce_network

    return lambda network: reduce_network(network).reduced


def _modes(solve: Callable[[Network], System], network: Network) -> ModalResult:
    return solve_modes(solve(network))


def clutch_sweep(
    network: Network,
    first: Stage,
    second: Stage,
    shares: Sequence[float],
    labels: Sequence[str] | None = None,
    measured_hz: float | None = None,
    reduced: bool = True,
    curve_points: int = 41,
    clutch: str | None = None,
) -> ClutchSweep:
    """Table 6: each stage alone, then each time share ``shares`` (fractions in the softer stage).

    first, second : the two stages, in the order the table names them (k_c3, k_c4).
    labels : one label per share (default 'x:1-x' in percent). The clutch mode is tracked by
    MAC over ``curve_points`` equal steps of the share plus every row's share. clutch : the
    coupling swept (default the ``clutch`` role).
    """
    if first.stiffness == second.stiffness:
        raise ModelError("the two clutch stages have the same stiffness; nothing to sweep")
    for x in shares:
        if not 0.0 <= x <= 1.0:
            raise ModelError(f"time share {x} is outside [0, 1]")
    soft, stiff = sorted((first, second), key=lambda s: s.stiffness)
    solve = model_solver(reduced)
    clutch = clutch_of(network, clutch).name

    def k_at(x: float) -> float:
        return effective_stiffness(soft.stiffness, stiff.stiffness, x)

    def at(x: float) -> ModalResult:
        return _modes(solve, with_coupling_stiffness(network, clutch, k_at(x)))

    grid = np.linspace(0.0, 1.0, curve_points)
    near = np.abs(grid[:, None] - np.asarray(shares, dtype=float)[None, :]).min(axis=1) < 1e-9
    grid = np.union1d(grid[~near], np.asarray(shares, dtype=float))  # the rows' shares exactly
    modals = [at(float(x)) for x in grid]
    tracked = track_selected_mode(modals, spring_mode(network, clutch))
    curve_hz = np.array([m.frequencies_hz[i] for m, i in zip(modals, tracked.index, strict=True)])
    names = labels or [f"{100 * x:g}:{100 * (1 - x):g}" for x in shares]
    columns = [(s.symbol, 1.0 if s is soft else 0.0) for s in (first, second)] + list(
        zip(names, shares, strict=True)
    )
    rows = []
    for name, x in columns:
        j = int(np.searchsorted(grid, x))
        m = modals[j]
        rows.append(
            SweepRow(
                name,
                x,
                k_at(x),
                m.frequencies_hz,
                m.descriptions,
                int(tracked.index[j]),
                bool(tracked.veering[j]),
            )
        )

    def clutch_hz(x: float) -> float:
        """The mode at share x of largest MAC with the tracked mode at the grid step nearest x."""
        j = int(np.argmin(np.abs(grid - x)))
        if grid[j] == x:
            return float(curve_hz[j])
        m = at(x)
        reference = weighted_shapes(modals[j])[:, [tracked.index[j]]]
        return float(m.frequencies_hz[nearest_mode(m, reference)])

    share = None
    if measured_hz is not None:
        share = matching_share(clutch_hz, measured_hz)
    k_match = None if share is None else k_at(share)
    return ClutchSweep(
        soft,
        stiff,
        tuple(rows),
        grid,
        curve_hz,
        tracked.mac,
        tracked.veering,
        measured_hz,
        share,
        k_match,
        reduced,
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
    clutch = clutch_of(network).name
    for reduced, model in ((True, "reduced"), (False, "full")):
        solve = model_solver(reduced)

        def f_at(k: float, solve: Callable[[Network], System] = solve) -> float:
            modal = _modes(solve, with_coupling_stiffness(network, clutch, k))
            return float(modal.frequencies_hz[clutch_mode(modal)])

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
    group: str | None = None,
    steps: int = 25,
) -> float:
    """Stiffness [N·m/rad] in [low, high] of the shafts in ``group`` (default the clutch,
    :func:`~drivetrain_cli.model.variants.clutch_of`) that puts the mode they name at
    ``target_hz``.

    The mode is the one of the group's kind (``clutch``, ``flywheel``; analysis.describe), else
    the one the group leads (:meth:`ModalResult.select`), tracked by MAC down ``steps``
    geometric steps from ``high`` to ``low`` (:func:`~.clutch.track_selected_mode`); the root
    between the two steps that bracket it is refined by scipy.optimize.brentq.
    """
    from scipy.optimize import brentq

    solve = model_solver(reduced)
    if group is None:
        clutch = clutch_of(network).name
        selector = CLUTCH

        def varied(k: float) -> Network:
            return with_coupling_stiffness(network, clutch, k)
    else:
        selector = group_kind(group, "") or group

        def varied(k: float) -> Network:
            return with_stiffness(network, group, k)

    ks = np.geomspace(high, low, steps)
    modals = [_modes(solve, varied(float(k))) for k in ks]
    tracked = track_selected_mode(modals, selector)
    error = np.array([m.frequencies_hz[i] for m, i in zip(modals, tracked.index, strict=True)])
    error -= target_hz
    if error[0] == 0.0 or error[-1] == 0.0:
        return float(high if error[0] == 0.0 else low)
    crossings = np.flatnonzero(np.sign(error[:-1]) != np.sign(error[1:]))
    if crossings.size == 0:
        raise ModelError(
            f"no stiffness in [{low:g}, {high:g}] N·m/rad puts the {selector} mode at "
            f"{target_hz:g} Hz (it spans {error.min() + target_hz:.4g}-"
            f"{error.max() + target_hz:.4g} Hz there)"
        )
    i = int(crossings[0])
    reference = weighted_shapes(modals[i])[:, [tracked.index[i]]]

    def residual(k: float) -> float:
        m = _modes(solve, varied(k))
        return float(m.frequencies_hz[nearest_mode(m, reference)]) - target_hz

    return float(brentq(residual, ks[i + 1], ks[i], xtol=1e-10, rtol=1e-12))
