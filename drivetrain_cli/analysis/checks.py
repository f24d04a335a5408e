"""Design checks on computed results: pass or fail, the measured value, the limit, and the margin.

Every function is pure: it takes results (modes, FRFs) and limits, and returns a
:class:`CheckResult`. The verdict and the margin come from one number: the signed margin is
computed once, and the check passes when it is ≥ 0 (a value exactly at its limit passes with
margin 0, never -0). A check that cannot be evaluated (a mode that does not exist, or a name
that fits several modes) raises :class:`~drivetrain_cli.errors.ModelError`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ModelError
from .damping import Damping
from .frf import frequency_response
from .mac import mac_matrix, pair_modes
from .modal import ModalResult
from .results import Results, ResultTable, serializable


@dataclass(frozen=True)
class CheckResult:
    """Outcome of one design check.

    value : the measured quantity (a frequency [Hz], a transmissibility [-], a deviation [%]).
    limit : the limit it was held against, same unit. margin : signed distance to the limit in
    ``unit``, > 0 when the check passes and < 0 when it fails (by how much). message : one line
    that says what was measured, against what, and by how much it passed or failed.
    """

    kind: str
    passed: bool
    value: float
    limit: float
    margin: float
    unit: str
    message: str


def order_band_hz(
    order: float, rpm_low: float, rpm_high: float, margin: float
) -> tuple[float, ...]:
    """Band [Hz] swept by ±``margin`` (a fraction) around engine order ``order`` over a speed range.

    The order line of a Campbell diagram is f = order·N/60 [Hz] for N [rpm] (e.g. order 2 of a
    four-cylinder four-stroke engine at 1800 rpm excites 60 Hz, paper Sec 3.1). A natural
    frequency f_n is "within ±m of the order" at some speed of the range when
    (1 - m)·f(N) ≤ f_n ≤ (1 + m)·f(N), so the forbidden band is
    [(1 - m)·order·N_low/60, (1 + m)·order·N_high/60].
    """
    return (1.0 - margin) * order * rpm_low / 60.0, (1.0 + margin) * order * rpm_high / 60.0


def order_clearance(
    modal: ModalResult, order: float, rpm_low: float, rpm_high: float, margin: float
) -> CheckResult:
    """No elastic natural frequency inside the band [lo, hi] of :func:`order_band_hz`.

    Each elastic mode's clearance is c = max(lo − f, f − hi) [Hz]: its distance outside the
    band, or minus the shift it needs to leave it. The check's margin is the least c, and it
    passes when that margin is ≥ 0 (a mode exactly on an edge is at the limit, like a frequency
    exactly at a 'below' limit).
    """
    lo, hi = order_band_hz(order, rpm_low, rpm_high, margin)
    band = (
        f"{lo:.2f}-{hi:.2f} Hz (order {order:g} ±{100 * margin:g} % over "
        f"{rpm_low:g}-{rpm_high:g} rpm)"
    )
    f = modal.frequencies_hz
    elastic = list(range(modal.n_rigid, f.size))
    if not elastic:
        return CheckResult("order-clearance", True, np.nan, lo, np.inf, "Hz", "no elastic modes")
    clearance = {k: max(lo - f[k], f[k] - hi) + 0.0 for k in elastic}  # + 0.0: never -0.0
    worst = min(elastic, key=lambda k: (clearance[k], k))
    value = float(clearance[worst])
    edge = lo if abs(f[worst] - lo) <= abs(f[worst] - hi) else hi
    what = f"mode {worst} ({modal.descriptions[worst]}) at {f[worst]:.2f} Hz"
    if value < 0.0:
        inside = sum(1 for k in elastic if clearance[k] < 0.0)
        others = f"; {inside - 1} more mode(s) inside" if inside > 1 else ""
        message = (
            f"{what} lies in {band}, resonant with the order at {60.0 * f[worst] / order:.0f} rpm; "
            f"it must move {-value:.2f} Hz ({-100 * value / f[worst]:.1f} %) to clear the "
            f"band{others}"
        )
    else:
        side = "below" if f[worst] < lo else "above"
        message = (
            f"clear: nearest {what} is {value:.2f} Hz ({100 * value / edge:.1f} %) {side} {band}"
        )
    return CheckResult("order-clearance", value >= 0.0, f[worst], edge, value, "Hz", message)


def mode_frequency(
    modal: ModalResult,
    selector: int | str,
    below: float | None = None,
    above: float | None = None,
) -> CheckResult:
    """The mode ``selector`` names (:meth:`ModalResult.select`: an index, or a kind such as
    ``clutch``, a spring group or a spring) below ``below`` [Hz] and/or above ``above`` [Hz].

    The margin [Hz] is the tighter of below − f and f − above; the check passes when it is ≥ 0.
    """
    if below is None and above is None:
        raise ModelError("a mode-frequency check needs 'below', 'above' or both")
    k = modal.select(selector)
    f = float(modal.frequencies_hz[k])
    rows = [
        (limit - f if word == "below" else f - limit, limit, word)
        for limit, word in ((below, "below"), (above, "above"))
        if limit is not None
    ]
    margin, limit, word = min(rows)
    verdict = "passes" if margin >= 0.0 else "fails"
    message = (
        f"mode {k} ({modal.descriptions[k]}) at {f:.2f} Hz {verdict} '{word} {limit:g} Hz' "
        f"by {abs(margin):.2f} Hz ({100 * abs(margin) / limit:.1f} %)"
    )
    return CheckResult("mode-frequency", margin >= 0.0, f, limit, margin, "Hz", message)


def transmissibility_limit(
    modal: ModalResult,
    damping: Damping,
    excite: str,
    response: str,
    below: float,
    at: float | None = None,
    band: tuple[float, float] | None = None,
    points: int = 2001,
) -> CheckResult:
    """|TR_αj| = |θ̇α/θ̇j| for a unit torque at j (paper Eq 32) below ``below``.

    At one frequency ``at`` [Hz] it is evaluated exactly; over ``band`` [Hz] it is the maximum
    over ``points`` equally spaced frequencies plus every natural frequency inside the band.
    """
    if (at is None) == (band is None):
        raise ModelError("give exactly one of 'at' and 'band'")
    if at is not None:
        grid = np.array([at])
        where = f"at {at:g} Hz"
    else:
        assert band is not None
        f = modal.frequencies_hz
        grid = np.union1d(np.linspace(band[0], band[1], points), f[(f > band[0]) & (f < band[1])])
        where = f"over {band[0]:g}-{band[1]:g} Hz"
    result = frequency_response(modal, grid, excite, damping)
    j = result.excitation
    tr = np.abs(result.response(result.transmissibility(), response))
    peak = int(np.argmax(tr))
    value = float(tr[peak])
    peak_at = "" if at is not None else f" (max at {grid[peak]:.2f} Hz)"
    margin = below - value
    verdict = "below" if margin >= 0.0 else "above"
    message = (
        f"|TR_{response}{j}| {where} is {value:.4g}{peak_at}, {abs(margin):.4g} "
        f"({100 * abs(margin) / below:.1f} %) {verdict} the limit {below:g}"
    )
    return CheckResult("transmissibility", margin >= 0.0, value, below, margin, "-", message)


def partner_modes(
    full: ModalResult, reduced: ModalResult, scale: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Full-model partner of each elastic mode of a reduced model, and their MAC.

    ``reduced.dofs`` name full-model DOFs, with θ_full[kept] = scale·θ_reduced. Partners are
    paired one to one by descending MAC on the kept DOFs (:mod:`drivetrain_cli.analysis.mac`,
    as ``drivetrain reduce`` pairs them). Returns the partner indices (into ``full``) and the MAC
    values, one per reduced elastic mode.
    """
    kept = [full.system.index(d) for d in reduced.dofs]
    a = np.asarray(scale, dtype=float)[:, None] * reduced.shapes[:, reduced.n_rigid :]
    mac = mac_matrix(a, full.shapes[kept, full.n_rigid :])
    partner = dict(pair_modes(mac))
    rows = [r for r in range(mac.shape[0]) if r in partner]
    if len(rows) < mac.shape[0]:
        raise ModelError("the reduced model has more elastic modes than the full model")
    return (
        np.array([full.n_rigid + partner[r] for r in rows], dtype=int),
        np.array([mac[r, partner[r]] for r in rows]),
    )


def reduction_agreement(
    full: ModalResult,
    reduced: ModalResult,
    scale: Sequence[float] | np.ndarray,
    tolerance: float,
    n_modes: int | None = None,
) -> CheckResult:
    """Reduced-model frequencies within ``tolerance`` (a fraction) of the full model's.

    Each elastic mode of the reduced model (the lowest ``n_modes``, default all) is compared with
    its partner of :func:`partner_modes`. The measured value is the largest relative deviation [%].
    """
    count = reduced.omega.size - reduced.n_rigid
    if n_modes is not None:
        count = min(count, n_modes)
    if count == 0:
        raise ModelError("the reduced model has no elastic modes to compare")
    pairs, mac = partner_modes(full, reduced, scale)
    pairs, mac = pairs[:count], mac[:count]
    f_full = full.frequencies_hz[pairs]
    f_red = reduced.frequencies_hz[reduced.n_rigid :][:count]
    deviation = 100.0 * np.abs(f_red - f_full) / f_full
    worst = int(np.argmax(deviation))
    limit = 100.0 * tolerance
    value = float(deviation[worst])
    margin = limit - value
    verdict = "within" if margin >= 0.0 else "outside"
    k_red = reduced.n_rigid + worst
    match = mac[worst]
    message = (
        f"worst of {count} reduced modes: mode {k_red} at {f_red[worst]:.3f} Hz against full "
        f"mode {pairs[worst]} at {f_full[worst]:.3f} Hz (MAC {match:.2f}), "
        f"{value:.3f} % apart, {abs(margin):.3f} % {verdict} the {limit:g} % limit"
    )
    return CheckResult("reduction", margin >= 0.0, value, limit, margin, "%", message)


@serializable
@dataclass(frozen=True)
class CheckOutcome:
    """One check of a config as reported: ``status`` is 'passed', 'failed' or 'error'.

    value, limit, margin : as in :class:`CheckResult`, NaN for an error; line : the check's
    line in the config file, or None; gear : the engaged gear of the variant it ran on ('2',
    'R', 'N'), None for a driveline without gears.
    """

    name: str
    kind: str
    status: str
    value: float
    limit: float
    margin: float
    unit: str
    message: str
    line: int | None
    gear: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "type": self.kind,
            "gear": self.gear,
            "status": self.status,
            "value": _finite(self.value),
            "limit": _finite(self.limit),
            "margin": _finite(self.margin),
            "unit": self.unit,
            "message": self.message,
            "line": self.line,
        }


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


@dataclass(frozen=True, repr=False, eq=False)
class CheckReport(Results):
    """The design checks of one config: each outcome, and the verdict.

    path, name : the config file and its model's name. status : 'error' if a check could not be
    evaluated, else 'failed' if one failed, else 'passed' (also with no checks).
    """

    kind = "check"

    path: str
    name: str
    outcomes: tuple[CheckOutcome, ...]

    @property
    def status(self) -> str:
        statuses = {o.status for o in self.outcomes}
        return "error" if "error" in statuses else "failed" if "failed" in statuses else "passed"

    @property
    def exit_code(self) -> int:
        """0 every check passed, 1 one failed, 2 one could not be evaluated."""
        return {"passed": 0, "failed": 1}[self.status] if self.status != "error" else 2

    @property
    def title(self) -> str:
        if not self.outcomes:
            return f"{self.path}: no checks (add a 'checks:' section)"
        passed = sum(o.status == "passed" for o in self.outcomes)
        return f"{self.path}: {passed}/{len(self.outcomes)} checks passed"

    @property
    def messages(self) -> list[str]:
        """One line per check: its status, its name and what it measured."""
        return [f"{o.status}: {o.name}: {o.message}" for o in self.outcomes]

    def columns(self) -> dict[str, Any]:
        outcomes = self.outcomes
        return {
            "check": [o.name for o in outcomes],
            "type": [o.kind for o in outcomes],
            "gear": [o.gear or "" for o in outcomes],
            "status": [o.status for o in outcomes],
            "value": [o.value for o in outcomes],
            "limit": [o.limit for o in outcomes],
            "margin": [o.margin for o in outcomes],
            "unit": [o.unit for o in outcomes],
            "message": [o.message for o in outcomes],
            "line": [o.line for o in outcomes],
        }

    def table(self) -> ResultTable:
        c = self.columns()
        keys = ("check", "gear", "status", "value", "limit", "margin", "unit")
        return ResultTable(self.title, {k: c[k] for k in keys})

    def payload(self) -> dict[str, Any]:
        """The `check --json` document (the batch report of one config, checks only)."""
        return {
            "path": self.path,
            "name": self.name,
            "status": self.status,
            "analyses": [],
            "files": [],
            "checks": [o.as_dict() for o in self.outcomes],
            "errors": [],
            "warnings": [],
        }
