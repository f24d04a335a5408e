"""`simulate` of a config with ``sources:``: every source's harmonics at its own DOF with its
phases, counted in orders of the speed the run turns at (the engine role's), as `orders`
superposes them (:mod:`..analysis.orders_sources`), and each motor's mean torque at its own DOF
(:func:`source_means`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis.modal import kinematic_ratios
from ..config import LoadedConfig
from ..errors import ConfigError, DrivetrainError
from .orders_sources import sources_of


def source_harmonics(
    loaded: LoadedConfig, system: Any, at: str, rpm: float
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]:
    """Every source's harmonics at ``rpm`` [rpm] of ``at`` (the DOF whose speed the run
    holds): orders referred to ``at``'s speed, o·|ρ_s| [per rev]; 0-peak amplitudes [N·m] at
    each source's own speed; the DOF each acts at; phases σ_s·φ [rad] (a counter-rotating
    source's conjugated). The sources' reference DOF must be ``at``."""
    sources, ratios, reference = sources_of(loaded, system)
    if reference != system.resolve(at):
        raise DrivetrainError(
            f"simulate turns {at!r} at the run's speed, but the sources count orders of "
            f"{reference!r}: set network.roles.engine to {reference!r}"
        )
    orders, amps, sites, phases = [], [], [], []
    for source, ratio in zip(sources, ratios, strict=True):
        h = source.at(rpm * abs(ratio))
        sign = 1.0 if ratio >= 0.0 else -1.0
        for o, a, p in zip(h.orders, h.amplitude, h.phase_deg, strict=True):
            orders.append(float(o) * abs(ratio))
            amps.append(float(a))
            sites.append(system.resolve(source.dof))
            phases.append(sign * float(np.radians(p)))
    return np.array(orders), np.array(amps), tuple(sites), np.array(phases)


RAMP_POINTS = 401
"""Speeds on which a run-up samples every source's amplitudes across its ramp (linear between,
as the engine table's rows are): the crank model's ω² inertia torque is then within
(Δn/n)²/4 of exact, Δn the grid step [rpm] (1e-4 at 20 rpm steps from 1000 rpm)."""


def source_table(
    loaded: LoadedConfig, system: Any, at: str, speeds: np.ndarray
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]:
    """Every source's harmonics at ``speeds`` (g,) [rpm of ``at``], the speeds a run passes:
    orders (h,) [per rev of ``at``], the 0-peak amplitude table (h, g) [N·m], sites and phases
    [rad] (:func:`source_harmonics` at each speed). Each source's orders follow the speed
    reference at its fixed speed ratio, so its orders, sites and phases are those of every
    speed and only its amplitudes change."""
    orders, first, sites, phases = source_harmonics(loaded, system, at, float(speeds[0]))
    table = np.empty((first.size, speeds.size))
    table[:, 0] = first
    for k, rpm in enumerate(speeds[1:], start=1):
        found, level, _, _ = source_harmonics(loaded, system, at, float(rpm))
        if not np.array_equal(found, orders):
            raise DrivetrainError(
                f"the sources' orders change between {speeds[0]:g} and {rpm:g} rpm: a ramp "
                "needs each source's orders at every speed of it"
            )
        table[:, k] = level
    return orders, table, sites, phases


def source_means(loaded: LoadedConfig, system: Any) -> tuple[tuple[str, float], ...]:
    """(DOF, T [N·m]) of every source whose mean torque is applied at its DOF: a motor's
    ``mean_torque`` (its air-gap torque, the point its ripple tables are read at; Jahns & Soong,
    IEEE Trans. Ind. Electron. 43(2), 1996), positive where it drives, so that it acts along the
    DOF's rigid-body rotation: T = sign(ρ)·T_mean, ρ the DOF's speed ratio to the reference
    (a gear mesh counter-rotates, paper Eqs 13-19). Not applied: a cardan's ``mean_torque``,
    the torque that passes through the joint from the shaft driving it (its fluctuation is the
    source, Seherr-Thoss et al. 2006, ch. 1); an engine source's mean gas torque (the engine's
    brake torque at the engine role is the scenario's ``mean_torque``: the friction between
    them is not modelled). The same mean the linear ``orders`` reads the motor's tables at."""
    sources, _, reference = sources_of(loaded, system)
    ratios = kinematic_ratios(system, reference)
    base = float(system.selector(reference) @ ratios)
    out = []
    for source in sources:
        if source.kind != "motor" or source.mean_torque == 0.0:
            continue
        dof = system.resolve(source.dof)
        rho = float(system.selector(dof) @ ratios) / base
        out.append((dof, (-1.0 if rho < 0.0 else 1.0) * float(source.mean_torque)))
    return tuple(out)


def check_means(
    loaded: LoadedConfig, scenario: Any, at: str, means: tuple[tuple[str, float], ...]
) -> None:
    """Refuse a mean torque given twice at the engine role ``at``: the scenario's
    ``mean_torque`` and a motor source's there (their sum would be taken)."""
    twice = [d for d, _ in means if d == at]
    if scenario.mean_torque != 0.0 and twice:
        names = [s.name for s in loaded.config.sources or [] if s.kind == "motor"]
        raise loaded.locate(
            ConfigError(
                f"the mean torque at {at!r} is given twice: the scenario's mean_torque "
                f"({scenario.mean_torque:g} N·m) and the motor source's mean_torque (candidates: "
                f"{', '.join(repr(n) for n in names)}); give it once, at the source",
                field="simulate.scenarios",
            )
        )
