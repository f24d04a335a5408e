"""Effective stiffness of a multi-stage clutch from its vibration amplitude (paper Sec. 3.4).

The relative angle across the clutch is δ(t) = δ_m + A·sin ψ, ψ = ωt [rad], about a mean angle
δ_m set by the mean torque on the static curve (Fig 9), δ_m = T⁻¹(T_mean). δ_m is held there for
every A: once the swing crosses stages unevenly, the cycle mean of T(δ_m + A·sin ψ) drifts from
T_mean, and the bias describing function would re-solve δ_m from it (Gelb & Vander Velde 1968,
ch. 5); that is not done. Two linearisations of the curve T(δ):

* **time shares** (the paper's assumption behind Table 6): stage j is "on" for the fraction of
  the period that δ spends in its band, and k_share = Σ_j x_j·k_j. With ψ uniform on [0, 2π),
  P(sin ψ ≤ s) = 1/2 + asin(s)/π, so the share of a band [lo, hi] is
  x = (1/π)·[asin(u_hi) − asin(u_lo)], u = clip((edge − δ_m)/A, −1, 1); a band centred on the
  mean, |δ − δ_m| ≤ a, gets (2/π)·asin(a/A) for A > a.
* **describing function** (first-harmonic equivalent linearisation; Gelb & Vander Velde,
  Multiple-Input Describing Functions and Nonlinear System Design, 1968, ch. 2 and the
  bias-plus-sinusoid input of ch. 5): k_eq(A) = (1/(πA))·∫₀^{2π} T(δ_m + A sin ψ)·sin ψ dψ.
  Written as T = c + k_N·δ + Σ_b Δk_b·(δ − b)₊, each ramp contributes
  Δk_b·R(u_b), u_b = (b − δ_m)/A, R(u) = 1/2 − [asin u + u·√(1−u²)]/π for |u| < 1
  (R = 1 below, 0 above). For a symmetric two-stage spring (k1 for |δ| < a, k2 beyond, δ_m = 0)
  this is k_eq = k2 + (k1 − k2)·(2/π)·[asin(a/A) + (a/A)·√(1 − (a/A)²)] for A > a, the
  dead-zone / saturation describing function of Gelb & Vander Velde, ch. 2. A preload P
  (:attr:`ClutchCurve.preload`) adds the relay term 4P/(πA)·√(1 − (δ_m/A)²) for |δ_m| < A; the
  time share sees no preload (a step has no slope). Friction hysteresis gives the describing
  function a quadrature (damping) part only, which is left out of both stiffnesses. δ_m is
  :meth:`ClutchCurve.operating_angle`, 0 while |T_mean| ≤ P.

Integrating by parts, k_eq = (1/π)∫T'(δ)·cos²ψ dψ while k_share = (1/2π)∫T'(δ) dψ: both average
the local slope, the time share uniformly in time (weighting the turning points, where δ dwells),
the describing function with weight 2cos²ψ (weighting the passages through the mean). Both lie
between the softest and stiffest stage touched.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model import Network
from ..model.clutch import ClutchCurve
from ..model.system import System
from .damping import Damping, ModalDamping
from .describe import CLUTCH, SECOND_GROUP_SHARE, group_kind, group_kinds
from .frf import frequency_response
from .mac import VEERING_MAC, mac_matrix
from .modal import ModalResult, solve_modes
from .orders import bracketed_root


def _asin_cdf(u: np.ndarray) -> np.ndarray:
    """asin of u clipped to [−1, 1]."""
    return np.arcsin(np.clip(u, -1.0, 1.0))


def stage_shares(curve: ClutchCurve, mean_angle: float, amplitude: np.ndarray) -> np.ndarray:
    """(N, a) time share of each stage over one period of δ_m + A·sin ψ (sums to 1).

    mean_angle δ_m [rad]; amplitude A [rad], (a,) > 0. Each stage is two bands, ±[a_(j−1), a_j].
    """
    A = np.atleast_1d(np.asarray(amplitude, dtype=float))
    if np.any(A <= 0.0):
        raise ModelError("clutch amplitudes must be > 0 rad")
    edges = np.concatenate([[0.0], curve.transitions, [np.inf]])

    def band(lo: float, hi: float) -> np.ndarray:
        return (_asin_cdf((hi - mean_angle) / A) - _asin_cdf((lo - mean_angle) / A)) / np.pi

    shares = np.array([band(lo, hi) + band(-hi, -lo) for lo, hi in itertools.pairwise(edges)])
    return shares


def share_stiffness(curve: ClutchCurve, mean_angle: float, amplitude: np.ndarray) -> np.ndarray:
    """(a,) time-share-weighted stiffness Σ_j x_j·k_j [N·m/rad] (paper Table 6's assumption)."""
    return curve.stiffness @ stage_shares(curve, mean_angle, amplitude)


def _ramp(u: np.ndarray) -> np.ndarray:
    """R(u): describing function of the unit ramp (δ − b)₊ for u = (b − δ_m)/A."""
    c = np.clip(u, -1.0, 1.0)
    return 0.5 - (np.arcsin(c) + c * np.sqrt(1.0 - c * c)) / np.pi


def describing_stiffness(
    curve: ClutchCurve, mean_angle: float, amplitude: np.ndarray
) -> np.ndarray:
    """(a,) first-harmonic describing function k_eq(A) [N·m/rad] about δ_m [rad]."""
    A = np.atleast_1d(np.asarray(amplitude, dtype=float))
    if np.any(A <= 0.0):
        raise ModelError("clutch amplitudes must be > 0 rad")
    b, jump = curve.breakpoints()
    u = (b[:, None] - mean_angle) / A[None, :]
    # the preload step P·sign(δ): an ideal relay, 4P/(πA)·√(1 − (δ_m/A)²) while the swing
    # crosses δ = 0 (Gelb & Vander Velde 1968, ch. 5, the relay with a bias input)
    c = np.clip(mean_angle / A, -1.0, 1.0)
    relay = 4.0 * curve.preload / (np.pi * A) * np.sqrt(1.0 - c * c)
    return curve.stiffness[-1] + jump @ _ramp(u) + relay


def clutch_mode(modal: ModalResult) -> int:
    """Index of the clutch mode: the one mode of kind ``clutch``, whose largest share of strain
    energy sits in the clutch's spring group (modal strain energy; Friswell et al., Dynamics of
    Rotating Machines, 2010, §5.6). None or several is a ModelError naming the candidates."""
    return modal.select(CLUTCH)


def weighted_shapes(modal: ModalResult) -> np.ndarray:
    """(n, m) Lᵀ·φ with M = L·Lᵀ: their plain MAC is the mass-weighted MAC of the shapes,
    |φaᵀ·M·φb|² over the norms (Allemang, Sound & Vibration 37(8), 2003, pp. 14-23), for which
    the modes of one model are orthogonal."""
    return np.linalg.cholesky(modal.system.M).T @ modal.shapes


def nearest_mode(modal: ModalResult, reference: np.ndarray) -> int:
    """The elastic mode of ``modal`` of largest MAC with ``reference`` ((n, 1), weighted)."""
    values = mac_matrix(reference, weighted_shapes(modal))[0]
    values[: modal.n_rigid] = -1.0
    return int(np.argmax(values))


@dataclass(frozen=True)
class Candidate:
    """A mode that holds more than :data:`~.describe.SECOND_GROUP_SHARE` of its strain energy
    in the springs a selector names: its index, frequency [Hz] and that share [-]."""

    mode: int
    frequency_hz: float
    share: float


def selector_shares(modal: ModalResult, selector: str) -> np.ndarray:
    """(m,) share [-] of each mode's strain energy in the springs ``selector`` names: the groups
    of that kind (:func:`~.describe.group_kinds`: ``clutch`` is the clutch role's group), else
    the group, else the spring of that name (modal strain energy; Friswell et al. 2010, §5.6)."""
    wanted = selector.strip().lower()
    kinds = group_kinds(modal.system)
    groups = {g for g, k in kinds.items() if k == wanted} or {
        g for g in kinds if g.lower() == wanted
    }
    if groups:
        return np.array([sum(c.share(g) for g in groups) for c in modal.characters])
    rows = [i for i, s in enumerate(modal.system.springs) if s.name.lower() == wanted]
    return modal.energy_fractions[rows].sum(axis=0)


def pick_mode(
    modal: ModalResult, selector: str = CLUTCH
) -> tuple[int | None, tuple[Candidate, ...]]:
    """The mode ``selector`` names by strain energy alone, as ``modes`` labels it, and the
    candidates, largest share first: every elastic mode holding more than
    :data:`~.describe.SECOND_GROUP_SHARE` of its strain energy in the selector's springs (the
    share at which a description names a second group), the surging mode only where it holds
    more than the pick (``modes`` never calls it the clutch's, but then the clutch's energy sits
    mostly in it).

    The pick is the mode of the selector's kind (:meth:`ModalResult.matching`) of largest
    share, else the non-surging candidate of largest share, else None: no mode is the
    selector's. More than one candidate makes the pick ambiguous.
    """
    shares = selector_shares(modal, selector)
    f = modal.frequencies_hz
    held = [int(k) for k in range(modal.n_rigid, f.size) if shares[k] > SECOND_GROUP_SHARE]
    named = [k for k in modal.matching(selector) if k >= modal.n_rigid]
    surging = {k for k in held if modal.characters[k].kind == "surging"}
    pool = named or [k for k in held if k not in surging]
    chosen = max(pool, key=lambda k: (shares[k], -k)) if pool else None
    floor = -1.0 if chosen is None else shares[chosen]
    kept = {k for k in held if k not in surging or shares[k] > floor} | set(named)
    ranked = sorted(kept, key=lambda k: (-shares[k], k))
    return chosen, tuple(Candidate(k, float(f[k]), float(shares[k])) for k in ranked)


@dataclass(frozen=True)
class SelectedMode:
    """The mode a selector names at each step of a sweep.

    index : (p,) its index in each step. share : (p,) its share [-] of strain energy in the
    selector's springs. candidates : per step, every mode holding more than 30 % there (see
    :func:`pick_mode`); more than one makes the step ambiguous. by_mac : (p,) True where no mode
    was the selector's and the pick is the mode of largest MAC with a neighbour's. mac : (p,)
    mass-weighted MAC with the pick of the step before (1 at the first step). veering : (p,)
    that MAC below :data:`~.mac.VEERING_MAC`, or the dominant group changed.
    """

    index: np.ndarray
    share: np.ndarray
    candidates: tuple[tuple[Candidate, ...], ...]
    by_mac: np.ndarray
    mac: np.ndarray
    veering: np.ndarray

    @property
    def ambiguous(self) -> np.ndarray:
        """(p,) True where more than one mode holds more than 30 % in the selector's springs."""
        return np.array([len(c) > 1 for c in self.candidates], dtype=bool)


def track_selected_mode(modals: Sequence[ModalResult], selector: str = CLUTCH) -> SelectedMode:
    """The mode ``selector`` names (default the clutch mode) at every step of one sweep
    ``modals``, chosen at each step by its strain-energy share (:func:`pick_mode`), as
    ``modes`` labels it. MAC (mass-weighted, :func:`weighted_shapes`) is taken only between
    neighbouring steps: to say where the pick veers, and to bridge a step where no mode is the
    selector's (from the nearest step that has one). No such step anywhere is the first step's
    :meth:`ModalResult.select` error.
    """
    p = len(modals)
    picks = [pick_mode(m, selector) for m in modals]
    index = np.array([-1 if k is None else k for k, _ in picks])
    by_mac = index < 0
    if by_mac.all():
        modals[0].select(selector)
        raise ModelError(f"no mode is {selector!r} at any step")  # select raised already
    weighted = [weighted_shapes(m) for m in modals]

    def best_mac(step: int, towards: int) -> int:
        values = mac_matrix(weighted[towards][:, [index[towards]]], weighted[step])[0]
        values[: modals[step].n_rigid] = -1.0
        return int(np.argmax(values))

    while (index < 0).any():  # bridge one step a pass from the picked neighbours, outward
        known = index.copy()
        for step in np.flatnonzero(known < 0):
            near = [n for n in (step - 1, step + 1) if 0 <= n < p and known[n] >= 0]
            if near:
                index[step] = best_mac(int(step), min(near, key=lambda n: (by_mac[n], n)))
    mac = np.ones(p)
    veering = np.zeros(p, dtype=bool)
    for step in range(1, p):
        a, b = weighted[step - 1][:, [index[step - 1]]], weighted[step][:, [index[step]]]
        mac[step] = mac_matrix(a, b)[0, 0]
        before = modals[step - 1].characters[index[step - 1]].dominant_group
        now = modals[step].characters[index[step]].dominant_group
        veering[step] = mac[step] < VEERING_MAC or before != now
    share = np.array([selector_shares(m, selector)[k] for m, k in zip(modals, index, strict=True)])
    return SelectedMode(index, share, tuple(c for _, c in picks), by_mac, mac, veering)


SystemFor = Callable[[float], System]


@dataclass(frozen=True)
class AmplitudeSweep:
    """Both effective stiffnesses of the clutch and the clutch-mode frequencies they give.

    mean_torque [N·m], mean_angle δ_m [rad], amplitude (a,) [rad]; shares (N, a);
    stiffness_share, stiffness_df (a,) [N·m/rad]; frequency_share_hz, frequency_df_hz (a,) [Hz].
    """

    curve: ClutchCurve
    mean_torque: float
    mean_angle: float
    amplitude: np.ndarray
    shares: np.ndarray
    stiffness_share: np.ndarray
    stiffness_df: np.ndarray
    frequency_share_hz: np.ndarray
    frequency_df_hz: np.ndarray


def spring_mode(network: Network, clutch: str | None = None) -> str:
    """The mode selector (:meth:`ModalResult.select`) of a swept staged spring: ``clutch`` for
    the clutch role, else the kind its group names (``flywheel`` for a DMF arc spring), else the
    mode its group leads."""
    from ..model.variants import clutch_of

    spring = clutch_of(network, clutch)
    if spring.name == network.roles.get("clutch"):
        return CLUTCH
    return group_kind(spring.group, "") or spring.group


def clutch_frequencies(
    system_for: SystemFor, stiffness: Sequence[float], selector: str = CLUTCH
) -> np.ndarray:
    """Clutch-mode natural frequency [Hz] of the model built with each clutch ``stiffness``.

    The models are solved from the stiffest clutch down and the clutch mode is picked at each
    stiffness by its strain-energy share (:func:`track_selected_mode`), MAC bridging only a
    stiffness where no mode is the clutch's.
    """
    k = np.asarray(stiffness, dtype=float)
    steps = np.unique(k)[::-1]
    modals = [solve_modes(system_for(float(value))) for value in steps]
    tracked = track_selected_mode(modals, selector)
    hz = {
        float(value): float(m.frequencies_hz[i])
        for value, m, i in zip(steps, modals, tracked.index, strict=True)
    }
    return np.array([hz[float(value)] for value in k])


def amplitude_sweep(
    curve: ClutchCurve,
    mean_torque: float,
    amplitudes: np.ndarray,
    system_for: SystemFor,
    selector: str = CLUTCH,
) -> AmplitudeSweep:
    """Stage shares, k_share, k_eq and clutch-mode frequencies against amplitude A [rad].

    ``system_for(k)`` builds the driveline with clutch stiffness k [N·m/rad]. δ_m is where the
    static curve carries ``mean_torque`` [N·m]. The clutch mode is tracked over the stiffnesses
    (:func:`clutch_frequencies`); ``selector`` names the mode (:func:`spring_mode`).
    """
    A = np.asarray(amplitudes, dtype=float)
    dm = curve.operating_angle(mean_torque)
    k_share = share_stiffness(curve, dm, A)
    k_df = describing_stiffness(curve, dm, A)
    hz = clutch_frequencies(system_for, np.concatenate([k_share, k_df]), selector)
    return AmplitudeSweep(
        curve,
        float(mean_torque),
        dm,
        A,
        stage_shares(curve, dm, A),
        k_share,
        k_df,
        hz[: A.size],
        hz[A.size :],
    )


@dataclass(frozen=True)
class FixedPoint:
    """One self-consistent clutch amplitude: A = |δ from the FRF with k(A)|.

    method : "describing function" or "time share". amplitude [rad]; stiffness [N·m/rad];
    frequency_hz : clutch-mode frequency with that stiffness [Hz]; shares : (N,) stage shares;
    slope : dg/dA [-] of g(A) = A_frf(k(A)) − A at the root; stable : slope < 0, the
    turning-point criterion (necessary, not sufficient; see :func:`self_consistent_amplitude`).
    """

    method: str
    amplitude: float
    stiffness: float
    frequency_hz: float
    shares: np.ndarray
    slope: float
    stable: bool


def relative_amplitude(
    system: System,
    ends: tuple[str, str],
    excitation: str,
    torque: float,
    frequency_hz: float,
    damping: Damping | None = None,
) -> float:
    """0-peak |θ_a − θ_b| [rad] across the clutch for torque [N·m, 0-peak] at ``excitation``."""
    response = frequency_response(
        solve_modes(system), np.array([frequency_hz]), excitation, damping or ModalDamping()
    )
    d = system.selector(ends[0]) - system.selector(ends[1])
    return float(abs(d @ response.receptance[:, 0]) * torque)


def self_consistent_amplitude(
    curve: ClutchCurve,
    mean_torque: float,
    torque: float,
    frequency_hz: float,
    system_for: SystemFor,
    ends: tuple[str, str],
    excitation: str,
    damping: Damping | None = None,
    points: int = 240,
    selector: str = CLUTCH,
) -> tuple[FixedPoint, ...]:
    """Every amplitude A [rad] with A = |δ_FRF(k(A))| for both linearisations.

    torque : 0-peak harmonic torque [N·m] at ``excitation`` and ``frequency_hz`` [Hz]. Each
    k(A) lies between the softest and stiffest stage, so every root lies between the least and
    the largest FRF amplitude over that stiffness range; g(A) = A_frf(k(A)) − A is scanned on a
    log grid of ``points`` there and each sign change refined by a bracketed root search. The
    FRF amplitude is sampled at 64 stiffnesses only: a resonance sharper than that spacing (very
    light damping) can lift the true maximum above the scanned range. Roots where g only touches
    zero can be missed.

    ``stable`` is the turning-point (jump) criterion of harmonic balance: the branch between
    two vertical tangents, where the FRF amplitude grows faster than A (g' > 0), is unstable
    (Nayfeh & Mook, Nonlinear Oscillations, 1979, ch. 4, the Duffing primary resonance);
    g' < 0 is necessary for stability, not sufficient (no slow-flow or Floquet analysis).
    """
    if not torque > 0.0:
        raise ModelError("the self-consistent amplitude needs a harmonic torque > 0 N·m")
    dm = curve.operating_angle(mean_torque)
    cache: dict[float, float] = {}

    def a_frf(k: float) -> float:
        if k not in cache:
            cache[k] = relative_amplitude(
                system_for(k), ends, excitation, torque, frequency_hz, damping
            )
        return cache[k]

    k_span = np.linspace(curve.stiffness.min(), curve.stiffness.max(), 64)
    span = np.array([a_frf(float(k)) for k in k_span])
    if not span.min() > 0.0:
        raise ModelError(
            f"a torque at {excitation!r} does not deflect the clutch {ends[0]}-{ends[1]} at "
            f"{frequency_hz:g} Hz; there is no amplitude to make self-consistent"
        )
    grid = np.geomspace(0.5 * span.min(), 2.0 * span.max(), points)
    methods: dict[str, Callable[[np.ndarray], np.ndarray]] = {
        "describing function": lambda A: describing_stiffness(curve, dm, A),
        "time share": lambda A: share_stiffness(curve, dm, A),
    }
    roots: list[tuple[str, float, float, float]] = []  # method, A, k(A), dg/dA
    for name, stiff in methods.items():

        def g(A: float, stiff: Callable[[np.ndarray], np.ndarray] = stiff) -> float:
            return a_frf(float(stiff(np.array([A]))[0])) - A

        values = np.array([g(float(A)) for A in grid])
        for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0.0):
            if values[i] == 0.0 and i > 0:
                continue
            root = bracketed_root(g, float(grid[i]), float(grid[i + 1]), xtol=1e-12)
            h = 1e-6 * root
            slope = (g(root + h) - g(root - h)) / (2.0 * h)
            roots.append((name, root, float(stiff(np.array([root]))[0]), float(slope)))
    # the clutch mode at each root, tracked down the stiffness span the roots lie in
    hz = clutch_frequencies(system_for, [*k_span, *(k for _, _, k, _ in roots)], selector)
    hz = hz[k_span.size :]
    return tuple(
        FixedPoint(
            name,
            root,
            k,
            float(f),
            stage_shares(curve, dm, np.array([root]))[:, 0],
            slope,
            bool(slope < 0.0),
        )
        for (name, root, k, slope), f in zip(roots, hz, strict=True)
    )
