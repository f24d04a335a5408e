"""`clutch-sweep --amplitude`: the clutch's effective stiffness from its vibration amplitude.

The multi-stage clutch (paper Fig 9) swept over amplitude by time shares and by the describing
function, and the self-consistent amplitude at the operating point.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..config import LoadedConfig, load
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes, figure_bytes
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

if TYPE_CHECKING:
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
    from ..analysis.clutch import amplitude_sweep, self_consistent_amplitude, spring_mode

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
    labels = list(curve.labels)
    columns: dict[str, Any] = {"amplitude_rad": A, "amplitude_deg": np.degrees(A)}
    for j, lab in enumerate(labels):
        columns[f"share_stage_{lab} [-]"] = sweep.shares[j]
    columns["k_share [N*m/rad]"] = sweep.stiffness_share
    columns["k_df [N*m/rad]"] = sweep.stiffness_df
    columns["f_clutch_share_hz"] = sweep.frequency_share_hz
    columns["f_clutch_df_hz"] = sweep.frequency_df_hz
    outputs = Outputs()
    outputs.add("clutch_amplitude.csv", csv_bytes(columns))
    fp_rows = [_fixed_row(p, labels, measured) for p in fixed]
    if fp_rows:
        outputs.add("clutch_fixed_points.csv", csv_bytes(_fixed_view(fp_rows)))
    if plots:
        from ..report.plots.clutch import amplitude_figure

        bounds = np.concatenate([curve.transitions, -curve.transitions])
        edges = sorted({float(abs(b - sweep.mean_angle)) for b in bounds})
        figure = amplitude_figure(
            A,
            {
                "time share Σx_j·k_j": sweep.stiffness_share,
                "describing function": sweep.stiffness_df,
            },
            {"time share": sweep.frequency_share_hz, "describing function": sweep.frequency_df_hz},
            [(lab, float(k)) for lab, k in zip(labels, curve.stiffness, strict=True)],
            edges,
            measured,
            [(p.method, p.amplitude, p.frequency_hz) for p in fixed],
            f"{loaded.name} ({'reduced' if reduced else 'full'} model): clutch at mean torque "
            f"{mean_torque:g} N·m "
            f"(δ_m = {np.degrees(sweep.mean_angle):.3g}°)",
        )
        outputs.add("clutch_amplitude.png", figure_bytes(figure))
    payload = {
        "mean_torque": mean_torque,
        "mean_angle": sweep.mean_angle,
        "amplitude": A,
        "shares": {lab: sweep.shares[j] for j, lab in enumerate(labels)},
        "stiffness_share": sweep.stiffness_share,
        "stiffness_df": sweep.stiffness_df,
        "frequency_share_hz": sweep.frequency_share_hz,
        "frequency_df_hz": sweep.frequency_df_hz,
        "measured_hz": measured,
        "fixed_points": fp_rows,
    }

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        pick, step = shown_rows(A.size)
        view: dict[str, list] = {
            "A [deg]": [float(np.degrees(A[i])) for i in pick],
            "stage shares": [share_text(labels, sweep.shares[:, i], 2) for i in pick],
            "k_share": [float(sweep.stiffness_share[i]) for i in pick],
            "k_df": [float(sweep.stiffness_df[i]) for i in pick],
            "f_share": [float(sweep.frequency_share_hz[i]) for i in pick],
            "f_df": [float(sweep.frequency_df_hz[i]) for i in pick],
        }
        sampled = f"; 1 in {step} of {A.size} amplitudes and the last (all in the CSV)"
        console.print(
            table(
                f"{loaded.name}: clutch stiffness k [N·m/rad] and clutch mode f [Hz] against "
                f"amplitude A (0-peak), T_m = {mean_torque:g} N·m, "
                f"δ_m = {np.degrees(sweep.mean_angle):.4g}°; 'j:x': time share x of stage j"
                + (sampled if step > 1 else ""),
                view,
                digits=3,
            )
        )
        console.print(point_note)
        if fp_rows:
            fp_view = _fixed_view(fp_rows)
            fp_view["shares"] = [
                share_text(labels, [r["share_by_stage"][lab] for lab in labels], 2) for r in fp_rows
            ]
            console.print(
                table(
                    "self-consistent amplitudes (every branch): clutch stiffness k [N·m/rad], "
                    "clutch mode f [Hz]"
                    + (f", beside measured {measured:g} Hz" if measured else ""),
                    dict(zip(_FIXED_HEADS, fp_view.values(), strict=True)),
                    digits=3,
                )
            )

    return Run(outputs, payload, show)


_FIXED_KEYS = (
    "method",
    "amplitude_deg",
    "stiffness",
    "frequency_hz",
    "minus_measured_hz",
    "stable",
    "shares",
)
_FIXED_HEADS = ("method", "A [deg]", "k", "f", "f - measured", "branch", "stage shares")


def _fixed_view(rows: list[dict[str, Any]]) -> dict[str, list]:
    """Columns of the fixed-point table (CSV and terminal)."""
    view = {k: [r[k] for r in rows] for k in _FIXED_KEYS}
    view["stable"] = ["stable" if s else "unstable" for s in view["stable"]]
    view["minus_measured_hz"] = [
        float("nan") if v is None else v for v in view["minus_measured_hz"]
    ]
    return view


SHOWN_ROWS = 12  # terminal rows of a sweep, and its last amplitude (the CSV holds them all)


def shown_rows(n: int, most: int = SHOWN_ROWS) -> tuple[list[int], int]:
    """Every ``step``-th of ``n`` rows and the last one, ``step`` = ceil(n / most); and ``step``."""
    step = max(1, math.ceil(n / most))
    rows = list(range(0, n, step))
    return (rows if rows[-1] == n - 1 else [*rows, n - 1]), step


def share_text(labels: list[str], shares: Any, decimals: int) -> str:
    """'3:0.30 4:0.70': each stage with a time share > 0 [-] and its share."""
    return " ".join(
        f"{lab}:{x:.{decimals}f}" for lab, x in zip(labels, shares, strict=True) if x > 0.0
    )


def _fixed_row(p, labels: list[str], measured: float | None) -> dict[str, Any]:
    return {
        "method": p.method,
        "amplitude_rad": p.amplitude,
        "amplitude_deg": math.degrees(p.amplitude),
        "stiffness": p.stiffness,
        "frequency_hz": p.frequency_hz,
        "minus_measured_hz": p.frequency_hz - measured if measured is not None else None,
        "stable": p.stable,
        "shares": share_text(labels, p.shares, 3),
        "share_by_stage": dict(zip(labels, p.shares.tolist(), strict=True)),
    }
