"""Named errors. The CLI is the only place where they become exit codes."""

from __future__ import annotations


class DrivetrainError(Exception):
    """Base of every error drivetrain raises on purpose."""


class ConfigError(DrivetrainError):
    """A config file is malformed or describes an impossible driveline.

    Parameters
    ----------
    message : what is wrong and what is allowed.
    file : path of the config, as given by the user.
    line : 1-based line of the offending value, if known.
    field : dotted path of the field, e.g. ``transmission.gears.3.input_radius``.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        field: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.field = field

    def __str__(self) -> str:
        where = self.file or "<config>"
        if self.line is not None:
            where += f":{self.line}"
        head = f"{where}: {self.field}: " if self.field else f"{where}: "
        return head + self.message


class ConfigErrors(DrivetrainError):
    """Several independent problems found in one config; each is a :class:`ConfigError`."""

    def __init__(self, errors: list[ConfigError]) -> None:
        super().__init__("\n".join(str(e) for e in errors))
        self.errors = errors


class ModelError(DrivetrainError):
    """A model (network, system) cannot be built or analysed as asked."""
