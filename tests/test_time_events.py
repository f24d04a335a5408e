"""Located contact events against exact piecewise solutions (issue 18, items 9-10).

One mesh between two inertias, no other coupling, a constant torque at one end taken by a load
at the other: the mesh deflection x is then a single mass m_e between two flanks under a
constant acceleration a, with closed-form pieces. In flight x = x₀ + v₀τ + ½aτ²; in contact on
the + flank (penalty law) ü + 2ζω·u̇ + ω²·u = 0 for u = x − b − a/ω², ω² = k/m_e,
2ζω = c/m_e, until the contact force k(x − b) + c·ẋ falls to zero (Den Hartog, Mechanical
Vibrations, 4th ed., 1956, §2.6 and §8.2). Under Newton's restitution law a bounce at speed u
flies 2·e·u/a and comes back at e·u (the bouncing ball: Brogliato, Nonsmooth Mechanics, 1999,
§4.2). Every switching time of the reference is a root of a closed form, found to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from drivetrain_cli.analysis import ModalDamping
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.events import ENTRY, EXIT
from drivetrain_cli.analysis.time.impact import ImpactLaw, simulate_impacts
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import wheel_rattle
from drivetrain_cli.analysis.time.model import build_time_model
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh, Inertia, Network

IW, IG, RA, RB, KG, GAP = 4.0e-4, 2.0e-3, 0.03, 0.05, 2.0e8, 2.0e-4  # SI; GAP total clearance
B = GAP / 2
T = 2.0  # N·m at the wheel
M_E = 1.0 / (RA**2 / IW + RB**2 / IG)  # 0.312 kg: not 1
A_REL = RA * T / IW + RB * (T * RB / RA) / IG  # free relative acceleration [m/s²]
METHODS = ["RK45"] + ([COMPILED] if kernel.available() else [])


def pair_model(contact_damping: float, modal: float = 0.0):
    net = Network(
        "pair",
        (Inertia("w", IW), Inertia("g", IG)),
        (GearMesh("mesh", "w", "g", RA, RB, KG, backlash=GAP),),
        {"engine": "w", "vehicle": "g"},
    )
    model = build_time_model(net, damping=ModalDamping((modal,)), contact_damping=contact_damping)
    ex = Excitation("w", 600.0, T, np.zeros(0), np.zeros(0), "g")
    return model, ex


def rest(model):
    return np.zeros(model.n), np.zeros(model.n)


class Exact:
    """The piecewise closed-form x(t) of the penalty law from rest at x = 0 (module docstring):
    pieces (t_start, kind, data), 'free' data (x₀, v₀), 'contact' data (u₀, u̇₀)."""

    def __init__(self, zeta: float, until: float):
        self.w = np.sqrt(KG / M_E)
        self.z = zeta
        self.wd = self.w * np.sqrt(1.0 - zeta**2)
        self.pieces, self.switches = [], []
        t, x, v = 0.0, 0.0, 0.0
        while t < until:
            self.pieces.append((t, "free", (x, v)))
            tau = self._next(lambda s, x=x, v=v: self._g_free(x, v, s))
            if tau is None:
                break
            t += tau
            x, v = self._free(x, v, tau)
            self.switches.append((t, ENTRY))
            u0 = x - B - A_REL / self.w**2
            self.pieces.append((t, "contact", (u0, v)))
            tau = self._next(lambda s, u0=u0, v=v: -self._force(u0, v, s))
            if tau is None:
                break
            t += tau
            u, v = self._contact(u0, v, tau)
            x = u + B + A_REL / self.w**2
            self.switches.append((t, EXIT))

    def _free(self, x, v, s):
        return x + v * s + 0.5 * A_REL * s**2, v + A_REL * s

    def _g_free(self, x, v, s):
        xs, vs = self._free(x, v, s)
        a = KG * (xs - B)
        return min(a, a + 2 * self.z * self.w * M_E * vs)

    def _contact(self, u0, v0, s):
        z, w, wd = self.z, self.w, self.wd
        A, Bc = u0, (v0 + z * w * u0) / wd
        e = np.exp(-z * w * s)
        u = e * (A * np.cos(wd * s) + Bc * np.sin(wd * s))
        du = e * ((Bc * wd - z * w * A) * np.cos(wd * s) - (A * wd + z * w * Bc) * np.sin(wd * s))
        return u, du

    def _force(self, u0, v0, s):
        u, du = self._contact(u0, v0, s)
        return M_E * (self.w**2 * u + A_REL + 2 * self.z * self.w * du)

    def _next(self, f, span: float = 0.05):
        """The first τ > 0 where f turns positive (scan, then Brent's method to round-off)."""
        grid = np.linspace(0.0, span, 200_001)[1:]
        values = np.array([f(s) for s in grid])
        up = np.flatnonzero(values > 0.0)
        if up.size == 0:
            return None
        i = up[0]
        lo = grid[i - 1] if i > 0 else 1e-15
        return brentq(f, lo, grid[i], xtol=1e-18, rtol=4 * np.finfo(float).eps)

    def x(self, t: np.ndarray) -> np.ndarray:
        starts = np.array([p[0] for p in self.pieces])
        out = np.empty_like(t)
        for i, ti in enumerate(t):
            k = np.searchsorted(starts, ti, side="right") - 1
            t0, kind, (p, q) = self.pieces[k]
            if kind == "free":
                out[i] = self._free(p, q, ti - t0)[0]
            else:
                out[i] = self._contact(p, q, ti - t0)[0] + B + A_REL / self.w**2
        return out


ZETA = 0.1
DURATION = 0.012


@pytest.fixture(scope="module")
def exact():
    return Exact(ZETA, DURATION)


def test_the_reference_bounces_and_then_stays_in_contact(exact):
    kinds = [k for _, k in exact.switches]
    assert kinds.count(ENTRY) >= 6 and kinds[-1] == ENTRY  # it bounces, then stays


@pytest.mark.parametrize("method", METHODS)
def test_penalty_events_are_the_exact_switching_times(method, exact):
    model, ex = pair_model(ZETA)
    h = simulate(model, ex, DURATION, 0.0, method=method, rtol=1e-9, start=rest(model))
    ev = h.events
    expected = np.array([t for t, _ in exact.switches])
    assert ev.kind.tolist() == [k for _, k in exact.switches]
    # rtol 1e-9 per switch; the errors of the early bounces carry into the later ones
    np.testing.assert_allclose(ev.times, expected, rtol=0, atol=1e-8 * DURATION)
    entry = ev.kind == ENTRY
    assert ev.impact[entry].all() and not ev.impact[~entry].any()  # every entry is from flight


@pytest.mark.parametrize("method", METHODS)
def test_penalty_accuracy_follows_rtol(method, exact):
    """The trajectory error is about rtol·b per smooth piece: at most 2·rtol·b·(switches + 1)
    at every rtol (measured 0.4-0.7 of that), and it falls in proportion to rtol. Before the
    entries were located (the force jumps by c·ẋ there) it was 8-20 times this bound:
    3.1e-4·b against 8.3e-6·b at rtol 1e-6 (DP54), with 60 % more evaluations."""
    model, ex = pair_model(ZETA)
    errors = []
    tolerances = np.array([1e-5, 1e-6, 1e-7, 1e-8])
    for rtol in tolerances:
        h = simulate(model, ex, DURATION, 0.0, method=method, rtol=rtol, start=rest(model))
        x = model.D_b[0] @ h.theta
        errors.append(np.max(np.abs(x - exact.x(h.t))) / B)
    bound = 2.0 * tolerances * (len(exact.switches) + 1)
    assert np.all(np.array(errors) <= bound), errors
    slope = np.polyfit(np.log(tolerances), np.log(errors), 1)[0]
    assert slope >= 0.8, errors


def test_restitution_bounces_are_the_closed_form_bouncing_ball():
    """From rest at x = 0: first impact at √(2b/a) with u₁ = √(2ab); the k-th flight lasts
    2·e^k·u₁/a and ends at e^k·u₁; below the capture speed the wheel is captured. Every
    crossing after a bounce is found, and the wheel never passes the flank in flight."""
    e, u1 = 0.6, np.sqrt(2 * A_REL * B)
    capture = u1 * e**7.5  # captured at the 9th impact
    model, ex = pair_model(0.0)
    h, events = simulate_impacts(
        model, ex, 4 * np.sqrt(2 * B / A_REL) / (1 - e), 0.0, ImpactLaw(e, capture),
        rtol=1e-10, start=rest(model),
    )  # fmt: skip
    k = np.arange(9)
    speeds = u1 * e**k
    times = np.sqrt(2 * B / A_REL) + np.concatenate([[0.0], np.cumsum(2 * e * speeds[:-1] / A_REL)])
    assert events.times.size >= 9
    np.testing.assert_allclose(events.speed[:9], speeds, rtol=1e-7)
    np.testing.assert_allclose(events.times[:9], times, rtol=1e-8)
    assert not events.captured[:8].any() and events.captured[8]
    flight = h.t < events.times[8]
    x = model.D_b[0] @ h.theta
    assert np.all(x[flight] <= B * (1 + 1e-7))


def test_restitution_on_paper_engine_runs_and_no_wheel_passes_its_flank():
    """The paper's gearbox, 6 of 7 meshes free at a time (the 6-against-7 crash): every mesh
    stays within its clearance plus the contact penetration, and the impacts are the events."""
    loaded = load("configs/paper_engine.yaml")
    drag = {k: (v, 0.0) for k, v in loaded.config.rattle.drag_torques.items()}
    model = build_time_model(loaded.network(), drag=drag)
    ex = Excitation("f", 1800.0, 150.0, np.array([2.0, 4.0]), np.array([180.0, 40.0]), "v")
    h, events = simulate_impacts(model, ex, 0.04, 0.01, ImpactLaw(0.5, 0.01), rtol=1e-7)
    x = model.D_b @ h.theta
    assert np.all(np.abs(x) <= 3.0 * model.backlash.half[:, None])
    assert events.times.size > 0
    steady = h.t[h.steady]
    counted = sum(
        (w.impacts_per_s + w.coast_impacts_per_s) * (steady[-1] - steady[0])
        for w in wheel_rattle(h)
    )
    assert counted == pytest.approx(np.count_nonzero(events.times >= h.settle), abs=1e-6)


def test_contact_damper_value_and_free_decay_in_contact():
    """c = 2(ζ_m + ζ_c)·√(k·m_e) with m_e = 1/(Ra²/I_w + Rb²/I_g) = 0.312 kg; against its flank
    (no separation) the mesh decays with ζ = ζ_m + ζ_c, the modal damping of the one elastic
    mode (2ζ_m·√(k·m_e) along the mesh) plus the contact damper (logarithmic decrement,
    δ = 2πζ/√(1 − ζ²))."""
    zeta_c, zeta_m = 0.05, 0.02
    model, ex = pair_model(zeta_c, zeta_m)
    # the one elastic mode is the mesh's: its modal damping is 2ζ_m·√(k·m_e) along the mesh,
    # all of it moved into the contact law, plus the contact damper
    critical = 2 * np.sqrt(KG * M_E)
    assert model.backlash.damping[0] == pytest.approx((zeta_m + zeta_c) * critical, rel=1e-9)
    assert np.abs(model.C).max() <= 1e-9 * zeta_m * critical  # none in flight
    w = np.sqrt(KG / M_E)
    x_eq = B + A_REL / w**2
    d = model.D_b[0]
    theta = d * (x_eq + 0.2 * A_REL / w**2) / (d @ d)  # deflected 20 % more: never separates
    h = simulate(model, ex, 40 * 2 * np.pi / w, 0.0, method=METHODS[-1], rtol=1e-10,
                 start=(theta, np.zeros(model.n)))  # fmt: skip
    assert h.events.times.size == 0
    u = d @ h.theta - x_eq
    peaks = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:])) + 1
    top = []
    for i in peaks[:6]:  # the peak of the parabola through the three samples around it
        p = np.polyfit(h.t[i - 1 : i + 2], u[i - 1 : i + 2], 2)
        top.append(np.polyval(p, -p[1] / (2 * p[0])))
    delta = np.mean(np.log(np.array(top[:-1]) / np.array(top[1:])))
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    assert zeta == pytest.approx(zeta_c + zeta_m, rel=2e-3)


def test_the_settling_time_is_discarded(exact):
    """The metrics count only impacts and contact after ``settle``: the damped bounces all
    happen in the first ms, then the wheel stays on its flank."""
    model, ex = pair_model(ZETA)
    last = exact.switches[-1][0]
    h = simulate(model, ex, DURATION, 0.0, method=METHODS[-1], rtol=1e-9, start=rest(model))
    (all_of_it,) = wheel_rattle(h)
    entries = sum(k == ENTRY for _, k in exact.switches)
    assert all_of_it.impacts_per_s == pytest.approx(entries / DURATION)
    assert all_of_it.contact_fraction < 1.0
    late = type(h)(**{**h.__dict__, "settle": last + 3e-3})  # 7.5 decay times of the contact
    (steady,) = wheel_rattle(late)
    assert steady.impacts_per_s == 0.0 and steady.coast_impacts_per_s == 0.0
    assert steady.contact_fraction == pytest.approx(1.0, abs=1e-12)
    assert steady.mesh_force_std == pytest.approx(0.0, abs=1e-3 * M_E * A_REL)
