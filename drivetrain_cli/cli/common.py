"""What every command shares: options, loading, damping and grid, errors, output and printing."""

from __future__ import annotations

import math
import re
import sys
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..config.loader import locate_model_error
from ..errors import ConfigError, ConfigErrors, DrivetrainError, ModelError
from ..model import System, assemble
from ..report.export import Outputs, json_text

if TYPE_CHECKING:
    from rich.console import Console

    from ..analysis import ModalDamping, RayleighDamping

ConfigArg = Annotated[Path, typer.Argument(help="driveline YAML config", show_default=False)]
OutOpt = Annotated[
    Path | None, typer.Option("--out", help="output folder (default: outputs/<config name>/)")
]
JsonOpt = Annotated[bool, typer.Option("--json", help="print JSON results on stdout, nothing else")]
NoPlotsOpt = Annotated[bool, typer.Option("--no-plots", help="skip the PNG figures")]
EngagedOpt = Annotated[
    str | None, typer.Option("--engaged", help="override the engaged gear: 1..n, R or N")
]
DmfOpt = Annotated[bool, typer.Option("--dmf", help="replace the flywheel by the config's DMF")]
ReducedOpt = Annotated[
    bool, typer.Option("--reduced", help="analyse the reduced model (paper Eqs 20-28)")
]
FminOpt = Annotated[float | None, typer.Option("--fmin", help="band: lowest frequency [Hz]")]
FmaxOpt = Annotated[float | None, typer.Option("--fmax", help="band: highest frequency [Hz]")]
PointsOpt = Annotated[int | None, typer.Option("--points", help="frequencies in the band")]


def prepare(
    config: Path,
    *,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
) -> tuple[LoadedConfig, System]:
    """Load ``config`` and assemble the system the options ask for (full or reduced)."""
    loaded = load(config)
    return loaded, variant_system(loaded, engaged=engaged, dmf=dmf, reduced=reduced)


def variant_system(
    loaded: LoadedConfig, *, engaged: str | None = None, dmf: bool = False, reduced: bool = False
) -> System:
    """The assembled system of one model variant; model errors point at the config file."""
    network = loaded.network(dmf=dmf, engaged=engaged)
    try:
        if not reduced:
            return assemble(network)
        from ..analysis.reduction import reduce_network

        return reduce_network(network).reduced
    except ModelError as exc:
        raise locate_model_error(loaded, exc) from None


def damping_model(loaded: LoadedConfig, zeta: float | None) -> ModalDamping | RayleighDamping:
    """The damping of the config, or one modal ratio from the command line."""
    from ..analysis import ModalDamping, RayleighDamping

    if zeta is not None:
        if not 0.0 <= zeta < 1.0:
            raise ConfigError(f"--damping must be in [0, 1), got {zeta}")
        return ModalDamping((zeta,))
    spec = loaded.config.damping
    if spec.rayleigh is not None:
        return RayleighDamping(spec.rayleigh.alpha, spec.rayleigh.beta)
    if isinstance(spec.modal, list):
        return ModalDamping(tuple(spec.modal))
    return ModalDamping((spec.modal if spec.modal is not None else 0.0,))


def frf_grid(
    loaded: LoadedConfig,
    fmin: float | None = None,
    fmax: float | None = None,
    points: int | None = None,
    log: bool = False,
) -> np.ndarray:
    """Frequencies [Hz] of the config's ``frf:`` band; each given option overrides its entry."""
    from ..analysis import frequency_grid

    spec = loaded.config.frf
    return frequency_grid(
        fmin or spec.fmin, fmax or spec.fmax, points or spec.points, log or spec.log
    )


def parse_span(text: str, option: str, unit: str | None = None) -> tuple[float, float, int | None]:
    """'LO:HI' or 'LO:HI:N' → (lo, hi, n); with ``unit`` (a dimension) values may carry units."""
    from ..units import UnitError, parse_quantity

    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ConfigError(f"{option} must be LO:HI or LO:HI:N, got {text!r}")
    try:
        lo, hi = (parse_quantity(p, unit) if unit else float(p) for p in parts[:2])
        n = int(parts[2]) if len(parts) == 3 else None
    except (UnitError, ValueError) as exc:
        raise ConfigError(f"{option}: cannot read {text!r} ({exc})") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi) or (
        n is not None and n < 2
    ):
        raise ConfigError(f"{option} needs 0 <= LO < HI (and N >= 2), got {text!r}")
    return lo, hi, n


def variant_tags(engaged: str | None, dmf: bool, reduced: bool = False) -> tuple[str, ...]:
    """Suffixes of the default output folder for a model variant."""
    return (f"gear{engaged}" if engaged else "", "reduced" if reduced else "", "dmf" if dmf else "")


def fail(message: str, code: int = 2) -> None:
    """Print ``message`` on stderr and exit with ``code``."""
    sys.stderr.write(message.rstrip() + "\n")
    raise typer.Exit(code)


@contextmanager
def guarded() -> Iterator[None]:
    """Turn drivetrain's errors into one clear message each and exit code 2; warnings to stderr."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield
        except ConfigErrors as exc:
            fail("\n".join(f"error: {e}" for e in exc.errors))
        except DrivetrainError as exc:
            fail(f"error: {exc}")
        finally:
            seen = set()
            for w in caught:
                text = f"warning: {w.message}"
                if text not in seen:
                    seen.add(text)
                    sys.stderr.write(text + "\n")


def output_folder(out: Path | None, name: str, *tags: str) -> Path:
    """``out``, or ``outputs/<name>[-tag...]`` under the working directory."""
    if out is not None:
        if out.exists() and not out.is_dir():
            raise ConfigError("--out names a file, not a folder", file=str(out))
        return out
    suffix = "".join(f"-{t}" for t in tags if t)
    return Path("outputs") / f"{safe_name(name)}{suffix}"


def safe_name(name: str) -> str:
    """``name`` as one plain folder name: no separators, no leading dot, never '.' or '..'."""
    cleaned = re.sub(r"[^A-Za-z0-9_.+-]+", "_", name).lstrip(".")
    return cleaned or "config"


@dataclass(frozen=True)
class Run:
    """What one analysis of a config produced, before anything is written.

    outputs : the staged files. payload : the ``--json`` document. show : prints the human view.
    """

    outputs: Outputs
    payload: dict[str, Any]
    show: Callable[[], Any]


def rich_console() -> Console:
    """The terminal the human views print on (rich is imported only when one is shown)."""
    from rich.console import Console

    return Console()


def finish(
    outputs: Outputs, folder: Path, payload: object, as_json: bool, show: Callable[[], Any]
) -> None:
    """Write the staged files, then print JSON or the human view and the files written."""
    written = outputs.commit(folder)
    if as_json:
        sys.stdout.write(json_text(payload))
        return
    show()
    rich_console().print(f"[dim]wrote {', '.join(str(p) for p in written)}[/dim]")
