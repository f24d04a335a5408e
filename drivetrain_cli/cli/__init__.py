"""The drivetrain command line (Typer). Commands parse, call the library, print and write."""

from __future__ import annotations

import typer

from . import batch, campbell, core, dmf, orders, reduce, reproduce, sweep
from . import simulate as time_domain

app = typer.Typer(
    name="drivetrain",
    help="Torsional vibration of vehicle drivelines: modes, FRFs, reduction, DMF, clutch.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
# registered in the order `drivetrain --help` lists them
app.command()(core.modes)
app.command()(core.frf)
app.command()(core.validate)
app.command()(reduce.reduce)
app.command()(dmf.dmf)
app.command("clutch-sweep")(sweep.clutch_sweep)
app.command()(reproduce.reproduce)
app.command()(batch.batch)
app.command()(batch.check)
app.command()(batch.schema)
app.command()(campbell.campbell)
app.command()(orders.orders)
app.command()(time_domain.simulate)


def main() -> None:
    """Console-script entry point."""
    app()
