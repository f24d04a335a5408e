"""`clutch-sweep --amplitude`: the clutch's effective stiffness from its vibration amplitude.

The multi-stage clutch (paper Fig 9) swept over amplitude by time shares and by the describing
function, and the self-consistent amplitude at the operating point.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..config import LoadedConfig, load
from ..errors import ConfigError
from ..report.export import csv_bytes
from .common import (
    OptionError,
    Run,
    damping_model,
    finish,
    output_folder,
    parse_span,
    rich_console,
    solver,
    variant_tags,
)
from .engine import engine_of, firing, torque_harmonic
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.clutch_results import ClutchAmplitude
    from ..model import System

MIN_AMPLITUDE, MAX_AMPLITUDE = math.radians(1e-6), 2.0 * math.pi  # 0-peak clutch angles [rad]
MAX_AMPLITUDES = 10_000  # amplitudes of a sweep (two modal solutions each)


def clutch_amplitude(
    config: Path,
    amplitude: str,
    mean_torque: str,
    *,
    reduced: bool = False,
    engaged: str | None = None,
    dmf: bool = False,
    measured: float | None = None,
    out: Path | None = None,
    as_json: bool = False,
    no_plots: bool = False,
    clutch: str | None = None,
) -> None:
    """`clutch-sweep --amplitude A1:A2[:N] --mean-torque T`: k_share(A), k_eq(A), frequencies,
    and the self-consistent amplitude at the operating point. Call inside ``guarded()``."""
    from ..units import UnitError, parse_quantity

    loaded = load(config)
    if dmf and clutch is None:
        raise OptionError(
            "--amplitude sweeps the multi-stage clutch of the SMF driveline; drop --dmf, or "
            "name a staged spring of the DMF driveline with --clutch (e.g. 'dmf spring')"
        )
    lo, hi, n = parse_span(amplitude, "--amplitude", "angle", max_n=MAX_AMPLITUDES)
    if not (lo >= MIN_AMPLITUDE and hi <= MAX_AMPLITUDE):
        raise OptionError(
            f"--amplitude {amplitude!r}: amplitudes must lie between "
            f"{math.degrees(MIN_AMPLITUDE):g} deg and {math.degrees(MAX_AMPLITUDE):g} deg "
            "(the grid is logarithmic)"
        )
    try:
        tm = parse_quantity(mean_torque, "torque")
    except UnitError as exc:
        raise OptionError(f"--mean-torque: {exc}") from None
    curve = clutch_curve_of(loaded, clutch, dmf=dmf, engaged=engaged)
    limit = float(curve.torque(MAX_AMPLITUDE))
    if not (math.isfinite(tm) and abs(tm) <= limit):
        raise OptionError(
            f"--mean-torque {mean_torque!r} winds the clutch beyond a full turn; the clutch "
            f"curve allows |T| <= {limit:.6g} N*m (the torque at 360 deg)"
        )
    measured = measured_frequency(loaded, measured)
    run = clutch_amplitude_run(
        loaded,
        (lo, hi, n or 60),
        tm,
        reduced,
        engaged,
        measured,
        plots=not no_plots,
        clutch=clutch,
        dmf=dmf,
    )
    folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced), "clutch-sweep")
    finish(run.outputs, folder, run.payload, as_json, run.show)


def measured_frequency(loaded: LoadedConfig, measured: float | None) -> float | None:
    """The clutch-mode frequency to compare with [Hz]: ``measured`` (the option), else the
    config's ``transmission.clutch.measured_hz``, else None (nothing was measured)."""
    if measured is not None:
        return measured
    tm = loaded.config.transmission
    return None if tm is None else tm.clutch.measured_hz


def clutch_curve_of(
    loaded: LoadedConfig,
    clutch: str | None = None,
    *,
    dmf: bool = False,
    engaged: str | None = None,
):
    """The multi-stage clutch (paper Fig 9) as a :class:`ClutchCurve`: the staged spring
    ``clutch`` (a coupling name, default the ``clutch`` role) of a network, else the template's
    transmission.clutch.stages."""
    from ..model.clutch import ClutchCurve

    tm = loaded.config.transmission
    if clutch is not None or tm is None:
        from ..errors import ModelError
        from ..model.variants import staged_curve

        try:
            return staged_curve(loaded.network(dmf=dmf, engaged=engaged), clutch)
        except ModelError as exc:
            if clutch is not None:
                raise OptionError(f"--clutch: {exc}") from None
            raise loaded.locate(
                ConfigError(
                    "clutch-sweep needs the clutch's stages (it needs a multi-stage clutch: a "
                    f"'type: staged' coupling as the clutch role, or --clutch NAME): {exc}",
                    field="network.roles.clutch",
                )
            ) from None
    if tm.clutch.stages is None:
        raise loaded.locate(
            ConfigError(
                "the amplitude sweep needs a multi-stage clutch: transmission.clutch.stages",
                field="transmission.clutch",
            )
        )
    stages = tm.clutch.stages
    return ClutchCurve(
        np.array([s.stiffness for s in stages]),
        np.array([s.end_angle for s in stages[:-1]]),
        tuple(s.label for s in stages),
    )


def clutch_system_factory(
    loaded: LoadedConfig,
    engaged: str | None,
    reduced: bool,
    name: str | None = None,
    dmf: bool = False,
):
    """k [N·m/rad] → the model with that clutch stiffness; and the clutch's two DOF names.
    ``name`` picks the staged spring (default: the ``clutch`` role)."""
    from ..model.variants import clutch_of, with_coupling_stiffness

    network = loaded.network(engaged=engaged, dmf=dmf)
    clutch = clutch_of(network, name)  # the clutch role, or the coupling named
    ends = (clutch.a, clutch.b)
    solve = solver(loaded, reduced)

    def system_for(k: float) -> System:
        return solve(with_coupling_stiffness(network, clutch.name, k))

    return system_for, ends


def clutch_amplitude_run(
    loaded: LoadedConfig,
    grid: tuple[float, float, int],
    mean_torque: float,
    reduced: bool = False,
    engaged: str | None = None,
    measured: float | None = None,
    plots: bool = True,
    clutch: str | None = None,
    dmf: bool = False,
) -> Run:
    """Stage the amplitude sweep (CSV, PNG) and the self-consistent fixed points."""
    result = amplitude_result(loaded, grid, mean_torque, reduced, engaged, measured, clutch, dmf)

    def extra() -> None:
        console = rich_console()
        console.print(result.point)
        if result.fixed:
            console.print(result.fixed_table())

    run = results_run(result, "clutch_amplitude.csv", "clutch_amplitude.png", plots, extra=extra)
    if result.fixed:
        run.outputs.add("clutch_fixed_points.csv", csv_bytes(result.fixed_columns()))
    return run


def amplitude_result(
    loaded: LoadedConfig,
    grid: tuple[float, float, int],
    mean_torque: float,
    reduced: bool = False,
    engaged: str | None = None,
    measured: float | None = None,
    clutch: str | None = None,
    dmf: bool = False,
) -> ClutchAmplitude:
    """The amplitude sweep on the log grid ``grid`` = (lo, hi, n) [rad] at ``mean_torque``
    [N·m], and the self-consistent amplitudes at the first operating point; ``clutch`` names
    the staged spring (default: the ``clutch`` role)."""
    from ..analysis.clutch import amplitude_sweep, self_consistent_amplitude, spring_mode
    from ..analysis.clutch_results import clutch_amplitude_result

    curve = clutch_curve_of(loaded, clutch, dmf=dmf, engaged=engaged)
    system_for, ends = clutch_system_factory(loaded, engaged, reduced, clutch, dmf)
    selector = spring_mode(loaded.network(engaged=engaged, dmf=dmf), clutch)
    A = np.geomspace(grid[0], grid[1], grid[2])
    sweep = amplitude_sweep(curve, mean_torque, A, system_for, selector)
    engine, _ = engine_of(loaded)
    fo = firing(engine)
    harmonic = torque_harmonic(engine, fo)
    operating = engine.operating_rpm[0] if engine.operating_rpm else None
    fixed: tuple = ()
    point_note = ""
    if operating is None or not harmonic.given:
        point_note = (
            f"no torque harmonic for the firing engine order {fo:g} in engine.harmonics: "
            "no self-consistent amplitude"
        )
    else:
        torque = float(harmonic.at(operating))
        f_exc = fo * operating / 60.0
        excitation = system_for(float(curve.stiffness[-1])).roles.get("engine", ends[0])
        fixed = self_consistent_amplitude(
            curve,
            mean_torque,
            torque,
            f_exc,
            system_for,
            ends,
            excitation,
            damping_model(loaded, None),
            selector=selector,
        )
        point_note = (
            f"operating point {operating:g} rpm: order {fo:g} at {f_exc:g} Hz, "
            f"{torque:g} N·m 0-peak at {excitation}"
        )
    return clutch_amplitude_result(loaded.name, reduced, sweep, measured, fixed, point_note)
