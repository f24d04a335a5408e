"""`clutch-sweep`: clutch stages and time shares, k_eff and natural frequencies (Sec 3.4, Table 6).

:func:`clutch_sweep_run` stages the sweep of :mod:`drivetrain_cli.studies.clutch` for the
command and for `batch`. With ``--amplitude`` the command hands over to :mod:`.clutch_amplitude`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

from ..api import Driveline
from ..errors import OptionError
from .clutch_amplitude import clutch_amplitude
from .common import Run, check_hz, driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .spans import DEFAULT_SHARES, parse_shares
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.sweep import ClutchSweep, Stage


def clutch_sweep_run(
    d: Driveline,
    *,
    stages: tuple[str, str] | None = None,
    shares: str = DEFAULT_SHARES,
    measured: float | None = None,
    plots: bool = True,
    clutch: str | None = None,
) -> Run:
    """Table 6's sweep, staged as clutch_sweep.csv/png with its JSON document and table.

    shares : 'a:b,...' text. measured : clutch-mode frequency [Hz] to match (default:
    transmission.clutch.measured_hz; with neither, no matching share).
    """

    def named() -> tuple[Stage, Stage]:  # the stages a message about bad shares names
        from ..studies.clutch import clutch_stages
        from ..studies.variant import Variant

        engaged = d.settings.engaged
        variant = Variant(None if engaged is None else str(engaged), bool(d.settings.dmf))
        return clutch_stages(d.loaded, stages, clutch, variant)

    pairs = parse_shares(shares, named)
    return clutch_sweep_staged(d.clutch_sweep(stages, pairs, measured, clutch=clutch), plots)


def clutch_sweep_staged(result: ClutchSweep, plots: bool = True) -> Run:
    """Table 6's sweep of ``result`` as clutch_sweep.csv/png with its JSON document and table."""
    after = [result.summary] if result.summary else []
    return results_run(result, "clutch_sweep.csv", "clutch_sweep.png", plots, after=after)


def clutch_sweep(
    config: ConfigArg,
    reduced: ReducedOpt = False,
    stages: Annotated[
        tuple[str, str] | None,
        typer.Option("--stages", help="two clutch stage labels, e.g. --stages 3 4"),
    ] = None,
    shares: Annotated[
        list[str] | None,
        typer.Option(
            "--shares",
            help=f"time shares first:second stage, comma-separated or repeated [{DEFAULT_SHARES}]",
        ),
    ] = None,
    measured: Annotated[
        float | None,
        typer.Option(
            "--measured",
            help="measured clutch-mode frequency [Hz] to match with a time share "
            "[transmission.clutch.measured_hz; none: no matching share]",
        ),
    ] = None,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
    amplitude: Annotated[
        str | None,
        typer.Option("--amplitude", help="clutch angle amplitudes A1:A2[:N], e.g. 0.1deg:8deg"),
    ] = None,
    mean_torque: Annotated[
        str | None,
        typer.Option("--mean-torque", help="mean clutch torque for --amplitude, N*m [0]"),
    ] = None,
    clutch: Annotated[
        str | None,
        typer.Option(
            "--clutch", help="the staged spring to sweep: a coupling name [the clutch role]"
        ),
    ] = None,
) -> None:
    """Clutch stages and time shares: k_eff and natural frequencies (paper Sec 3.4, Table 6)."""
    with guarded():
        if measured is not None:
            check_hz(measured, "--measured")
        if amplitude is not None:  # stiffness against amplitude
            if stages is not None or shares is not None:
                raise OptionError(
                    "--stages and --shares choose the time-share sweep; --amplitude sweeps "
                    "every stage by amplitude: drop them, or drop --amplitude"
                )
            clutch_amplitude(
                config,
                amplitude,
                "0" if mean_torque is None else mean_torque,
                reduced=reduced,
                engaged=engaged,
                dmf=dmf,
                measured=measured,
                out=out,
                as_json=as_json,
                no_plots=no_plots,
                clutch=clutch,
            )
            return
        if mean_torque is not None:
            raise OptionError(
                "--mean-torque is the mean clutch torque of the amplitude sweep: add "
                "--amplitude A1:A2, or drop --mean-torque"
            )
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        run = clutch_sweep_run(
            d,
            stages=stages,
            shares=DEFAULT_SHARES if shares is None else ",".join(shares),
            measured=measured,
            plots=not no_plots,
            clutch=clutch,
        )
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced), "clutch-sweep")
        finish(run.outputs, folder, run.payload, as_json, run.show)
