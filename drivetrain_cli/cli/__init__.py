"""The drivetrain command line (Typer). Commands parse, call the library, print and write."""

from __future__ import annotations

import typer

from . import batch, core, orders, paper

app = typer.Typer(
    name="drivetrain",
    help="Torsional vibration of vehicle drivelines: modes, FRFs, reduction, DMF, clutch.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
app.command()(core.modes)
app.command()(core.frf)
app.command()(core.validate)
paper.register(app)
batch.register(app)
orders.register(app)


def main() -> None:
    """Console-script entry point."""
    app()
