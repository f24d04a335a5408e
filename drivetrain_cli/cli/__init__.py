"""The drivetrain command line (Typer). Commands parse, call the library, print and write."""

from __future__ import annotations

from typing import Annotated

import typer

from .. import __version__
from . import (
    batch,
    campbell,
    compare,
    core,
    dmf,
    export,
    gears,
    orders,
    reduce,
    report,
    reproduce,
    sensitivity,
    simulate,
    study,
    sweep,
    tolerance,
)
from .options import StrictCommand

app = typer.Typer(
    name="drivetrain",
    help="Torsional vibration of vehicle drivelines: modes, FRFs, reduction, DMF, clutch.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
# registered in the order `drivetrain --help` lists them; every command refuses a repeated
# single-valued option (cli.options)
COMMANDS = (
    ("modes", core.modes),
    ("frf", core.frf),
    ("validate", core.validate),
    ("reduce", reduce.reduce),
    ("dmf", dmf.dmf),
    ("clutch-sweep", sweep.clutch_sweep),
    ("reproduce", reproduce.reproduce),
    ("report", report.report),
    ("batch", batch.batch),
    ("check", batch.check),
    ("schema", batch.schema),
    ("campbell", campbell.campbell),
    ("orders", orders.orders),
    ("sweep", study.sweep),
    ("gears", gears.gears),
    ("sensitivity", sensitivity.sensitivity),
    ("tolerance", tolerance.tolerance),
    ("compare", compare.compare),
    ("simulate", simulate.simulate),
    ("export", export.export),
)
for _name, _command in COMMANDS:
    app.command(_name, cls=StrictCommand)(_command)


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"drivetrain {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version", is_eager=True, callback=_print_version, help="print the version and exit"
        ),
    ] = False,
) -> None:
    """Torsional vibration of vehicle drivelines: modes, FRFs, reduction, DMF, clutch."""


def main() -> None:
    """Console-script entry point."""
    app()
