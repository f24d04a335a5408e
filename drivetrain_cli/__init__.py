"""drivetrain: torsional vibration of vehicle drivelines.

The library (model, analysis) takes and returns typed objects and numpy arrays and does no I/O;
:mod:`drivetrain_cli.config` reads YAML, :mod:`drivetrain_cli.report` writes files.
:class:`Driveline` (:mod:`drivetrain_cli.api`, imported on first use so that the model and
analysis stay free of YAML and pydantic) is the Python API over both: ``load(path)``, variants,
analyses returning results objects.
"""

from typing import Any

from ._version import __version__
from .analysis import FrequencyResponse, ModalResult, frequency_response, solve_modes
from .errors import ConfigError, DrivetrainError, ModelError
from .model import GearMesh, Inertia, Network, Shaft, System, Weld, assemble


def __getattr__(name: str) -> Any:
    """``Driveline``, ``Variant``, ``load`` and ``load_results`` on first use (PEP 562)."""
    if name in ("Driveline", "Variant", "load"):
        from . import api

        return getattr(api, name)
    if name == "load_results":
        from .analysis.results import load as load_results

        return load_results
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ConfigError",
    "Driveline",
    "DrivetrainError",
    "FrequencyResponse",
    "GearMesh",
    "Inertia",
    "ModalResult",
    "ModelError",
    "Network",
    "Shaft",
    "System",
    "Variant",
    "Weld",
    "__version__",
    "assemble",
    "frequency_response",
    "load",
    "load_results",
    "solve_modes",
]
