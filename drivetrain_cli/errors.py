"""Named errors. The CLI is the only place where they become exit codes."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class Arg:
    """A Python argument named in an error message: ``str()`` is its name (``points``), or
    ``python`` where a Python caller reads it otherwise (a call); the CLI shows the option that
    sets it (``--points``) in its place."""

    name: str
    python: str | None = None

    def __str__(self) -> str:
        return self.python or self.name


class Message(str):
    """An error message that names Python arguments: the text with each :class:`Arg` as its
    name, and ``parts`` (texts and :class:`Arg`) to render it with other names (the CLI's)."""

    parts: tuple[str | Arg, ...]

    def __new__(cls, *parts: str | Arg) -> Message:
        flat = tuple(q for p in parts for q in (p.parts if isinstance(p, Message) else (p,)))
        self = super().__new__(cls, "".join(str(p) for p in flat))
        self.parts = flat
        return self

    def render(self, names: Mapping[str, str]) -> str:
        """The text, each :class:`Arg` shown as ``names[arg]`` (else its own name)."""
        return "".join(p if isinstance(p, str) else names.get(p.name, str(p)) for p in self.parts)


def rendered(text: str, names: Mapping[str, str] | None = None) -> str:
    """``text``, its arguments shown by ``names`` if it is a :class:`Message`."""
    return text.render(names or {}) if isinstance(text, Message) else str(text)


class DrivetrainError(Exception):
    """Base of every error drivetrain raises on purpose."""

    def text(self, names: Mapping[str, str] | None = None) -> str:
        """``str(self)``, each argument its message names shown as ``names[arg]``."""
        return rendered(self.args[0], names) if self.args else ""


class _Located:
    """A message at a place in a config; ``str()`` is ``file:line: field: message``.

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
        return self.text()

    def text(self, names: Mapping[str, str] | None = None) -> str:
        """``file:line: field: message``, the message's arguments shown as ``names[arg]``."""
        where = self.file or "<config>"
        if self.line is not None:
            where += f":{self.line}"
        head = f"{where}: {self.field}: " if self.field else f"{where}: "
        return head + rendered(self.message, names)


class ConfigError(_Located, DrivetrainError):
    """A config file is malformed or describes an impossible driveline (the parameters of
    :class:`_Located`)."""

    @property
    def problems(self) -> list[ConfigError]:
        """The independent problems this error stands for (itself, unless several)."""
        return [self]


class ConfigErrors(ConfigError):
    """Several independent problems found in one config; each is a :class:`ConfigError`.

    ``file``, ``line``, ``field`` and ``message`` are those of the first problem, so code that
    reports one error still points somewhere true; ``str()`` renders every problem, one a line.
    """

    def __init__(self, errors: list[ConfigError]) -> None:
        flat = [p for e in errors for p in e.problems]
        if not flat:
            raise ValueError("ConfigErrors needs at least one problem")
        first = flat[0]
        super().__init__(first.message, file=first.file, line=first.line, field=first.field)
        self.errors = flat

    @property
    def problems(self) -> list[ConfigError]:
        return list(self.errors)

    def text(self, names: Mapping[str, str] | None = None) -> str:
        return "\n".join(ConfigError.text(e, names) for e in self.errors)


class ConfigWarning(_Located, UserWarning):
    """A config value that is allowed but probably not what was meant (a unit slip, a network in
    several parts). It never fails a run; ``str()`` is ``file:line: field: message``."""


ModelErrorReason = Literal[
    "unknown_dof", "zero_inertia", "singular_mass", "too_stiff", "kept_twice", "not_kept"
]


class ModelError(DrivetrainError):
    """A model (network, system) cannot be built or analysed as asked.

    The facts of the message ride along as data, so a caller that maps the error back to its
    source (the config loader points at the YAML line) never parses the text.

    Parameters
    ----------
    message : what is wrong and what is allowed.
    dof : name of the DOF (or network node) the error is about, if one.
    coupling : name of the coupling the error is about, if one.
    field : the parameter of that DOF or coupling at fault (``"inertia"``, ``"stiffness"``).
    reason : what kind of fault, where a caller needs to tell (:data:`ModelErrorReason`).
    """

    def __init__(
        self,
        message: str,
        *,
        dof: str | None = None,
        coupling: str | None = None,
        field: str | None = None,
        reason: ModelErrorReason | None = None,
    ) -> None:
        super().__init__(message)
        self.dof = dof
        self.coupling = coupling
        self.field = field
        self.reason = reason


class OptionError(DrivetrainError):
    """An argument of a study (or an option of a command) has a value it cannot take; the
    message names it.

    parts : the message, texts and :class:`Arg` mentions (a :class:`Message`); ``str()`` names
        each argument by its Python name, :meth:`text` by the names a caller gives (the CLI's
        options).
    argument : the Python argument at fault, if one (the CLI's ``--json`` error ``field`` is
        its option).
    option : the option at fault, where the CLI itself raises the error.
    """

    def __init__(
        self, *parts: str | Arg, argument: str | None = None, option: str | None = None
    ) -> None:
        super().__init__(Message(*parts))
        self.argument = argument
        self.option = option
