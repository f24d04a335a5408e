"""Every steady state `simulate` finds per speed (up/down sweeps, several starts): the speeds
and their forcing, the base period of each, and the time model (:mod:`..analysis.time.
branches`).

An rpm sweep applies what a steady `simulate` applies (the engine's orders, or every source
at its DOF with its phases) with the scenario's mean torque; a frequency sweep applies the
harmonic torque the harmonic balance's frequency sweep applies (``nlfrf.amplitude`` at
``nlfrf.excite``, mean ``nlfrf.mean_torque``), so that both solve one problem.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..config import LoadedConfig
from ..config.nlfrf import Nlfrf
from ..config.simulate import Scenario, Simulate
from ..errors import Arg, ModelError, OptionError
from .engine import engine_of, firing
from .orders_sources import default_order, has_sources
from .simulate import (
    check_duration,
    excitation,
    impact_law,
    pick_scenario,
    resolve_method,
    speeds_of,
    time_model,
)
from .spans import check_points

if TYPE_CHECKING:
    from ..analysis.time.integrate import Excitation
    from ..analysis.time.model import TimeModel
    from ..analysis.time.steady_states import SteadyStates
    from .variant import Variant

TWO_PI = 2.0 * math.pi


def frequencies_of(frequency: float | tuple[float, float], points: int) -> list[float]:
    """Frequencies [Hz]: one, or ``points`` from lo to hi."""
    if isinstance(frequency, tuple):
        lo, hi = (float(v) for v in frequency)
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi <= 1e5):
            raise OptionError(
                Arg("frequency"), f" must be (lo, hi) with 0 < lo < hi <= 1e5 Hz, got {frequency}"
            )
        return list(np.linspace(lo, hi, check_points(points, "points")))
    value = float(frequency)
    if not (math.isfinite(value) and 0.0 < value <= 1e5):
        raise OptionError(
            Arg("frequency"), f" must be a frequency > 0 and <= 1e5 Hz, got {frequency!r}"
        )
    return [value]


def harmonic_torque(loaded: LoadedConfig, model: TimeModel, spec: Nlfrf, hz: float) -> Excitation:
    """The harmonic balance's frequency-sweep forcing at ``hz`` [Hz] as a time excitation:
    nlfrf.amplitude at nlfrf.excite, mean nlfrf.mean_torque. The mean rotation turns at the
    engine's first operating speed (the drag's speed, as the harmonic balance takes it), the
    torque being the order ω/Ω of it; without one, at ω itself (order 1), which only a model
    without drag may take (its mean speed then moves nothing)."""
    from ..analysis.time.integrate import Excitation

    system = model.system
    at = spec.excite or system.roles.get("engine", system.dofs[0])
    if at not in system.dofs and at not in getattr(system, "nodes", ()):
        raise OptionError(f"nlfrf.excite {at!r} is not a DOF; candidates: {', '.join(system.dofs)}")
    engine = loaded.config.engine
    rpm = engine.operating_rpm[0] if engine is not None and engine.operating_rpm else 0.0
    w = TWO_PI * hz
    if rpm <= 0.0:
        if model.S_w.shape[0]:
            raise OptionError(
                "a frequency sweep of a model with drag torques needs engine.operating_rpm "
                "(the speed the drag is taken at)"
            )
        rpm = w * 30.0 / math.pi
    order = w / (TWO_PI * rpm / 60.0)
    return Excitation(
        at, rpm, spec.mean_torque, np.array([order]), np.array([spec.amplitude]),
        system.roles.get("vehicle"),
    )  # fmt: skip


def steady_states_result(
    loaded: LoadedConfig,
    variant: Variant,
    scenario: str | None,
    rpm: float | tuple[float, float] | None,
    frequency: float | tuple[float, float] | None,
    points: int,
    duration: float | None,
    sweep: str,
    starts: int,
    seed: int,
    tolerance: float,
) -> SteadyStates:
    """Every distinct steady state at each speed of ``rpm`` or ``frequency`` (module
    docstring), on ``variant``'s time model."""
    from ..analysis.periodic import common_base, response_harmonic
    from ..analysis.time.branches import Runs, check_search, every_state
    from ..analysis.time.steady_states import SpeedStates, SteadyStates, state_of

    check_search(sweep, starts, tolerance)
    if rpm is not None and frequency is not None:
        raise OptionError(
            Arg("rpm"), " (an rpm sweep) or ", Arg("frequency"), " (a frequency sweep), not both"
        )
    spec = loaded.config.simulate or Simulate()
    length = spec.duration if duration is None else check_duration(duration, spec.settle)
    notes = []
    method = resolve_method(spec, notes)
    if frequency is not None:
        hb = loaded.config.nlfrf or Nlfrf()
        if hb.amplitude is None:
            raise OptionError(
                "a frequency sweep needs nlfrf.amplitude (the 0-peak harmonic torque)"
            )
        name, chosen = "nlfrf", Scenario(mean_torque=hb.mean_torque)
        model, more = time_model(loaded, chosen, variant)
        exs = [harmonic_torque(loaded, model, hb, f) for f in frequencies_of(frequency, points)]
        bases, base_order, k = [TWO_PI * f for f in frequencies_of(frequency, points)], None, 1
        notes.append(f"harmonic torque nlfrf.amplitude {hb.amplitude:g} N·m at {exs[0].at!r}, "
                     f"mean nlfrf.mean_torque {hb.mean_torque:g} N·m")  # fmt: skip
    else:
        name, chosen = pick_scenario(loaded, spec, scenario)
        speeds = speeds_of(loaded, chosen, rpm, points)
        model, more = time_model(loaded, chosen, variant)
        exs = [excitation(loaded, model, chosen, r) for r in speeds]
        orders = [
            float(o) for o, a in zip(exs[0].orders, exs[0].amplitudes, strict=True) if a != 0.0
        ]
        if not orders:
            raise OptionError(
                "no torque orders to drive a periodic steady state (engine.harmonics or sources)"
            )
        try:
            base_order = common_base(orders)
        except ModelError as exc:
            raise OptionError(str(exc)) from None
        if has_sources(loaded):
            preferred = default_order(loaded, model.system, speeds[0])
        else:
            preferred = firing(engine_of(loaded)[0])
        k = response_harmonic(base_order, preferred)
        bases = [base_order * TWO_PI * r / 60.0 for r in speeds]
        notes.append(
            f"scenario {name!r}; base order {base_order:g}, amplitudes of order {k * base_order:g}"
        )
    runs = Runs(length, spec.settle, method, spec.rtol, impact_law(spec))
    found = every_state(model, exs, bases, k, runs, sweep, starts, seed, tolerance)
    table = tuple(
        SpeedStates(w, float(ex.rpm) if base_order else float("nan"), tuple(map(state_of, groups)))
        for w, ex, groups in zip(bases, exs, found, strict=True)
    )
    return SteadyStates(
        model.system.name, model.system.dofs, model.names_b, name, sweep, starts, seed,
        tolerance, k, base_order, length, spec.settle, table, tuple(notes + list(more)),
    )  # fmt: skip
