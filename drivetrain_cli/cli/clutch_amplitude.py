"""`clutch-sweep --amplitude`: the clutch's effective stiffness from its vibration amplitude.

The multi-stage clutch (paper Fig 9) swept over amplitude by time shares and by the describing
function, and the self-consistent amplitude at the operating point: the option checks and the
outputs of :func:`drivetrain_cli.studies.clutch.amplitude_result`.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..config import LoadedConfig, load
from ..report.export import csv_bytes
from ..studies.clutch import amplitude_result, clutch_curve_of, measured_frequency
from .common import (
    OptionError,
    Run,
    finish,
    output_folder,
    parse_span,
    rich_console,
    variant_tags,
)
from .views import results_run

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
