"""The studies behind the commands and :class:`~drivetrain_cli.api.Driveline`'s methods.

Each builder takes a loaded config (or solved modes) and typed arguments and returns the
results object its command prints and writes; none prints, writes a file or imports the CLI's
typer, rich or click, or matplotlib (the results objects import it when asked to plot). A value
a builder cannot take raises :class:`~drivetrain_cli.errors.OptionError`, naming the option.
"""
