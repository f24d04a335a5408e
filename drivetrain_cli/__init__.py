"""drivetrain: torsional vibration of vehicle drivelines.

The library (model, analysis) takes and returns typed objects and numpy arrays and does no I/O;
:mod:`drivetrain_cli.config` reads YAML, :mod:`drivetrain_cli.report` writes files.
"""

from .analysis import FrequencyResponse, ModalResult, frequency_response, solve_modes
from .errors import ConfigError, DrivetrainError, ModelError
from .model import GearMesh, Inertia, Network, Shaft, System, Weld, assemble

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "DrivetrainError",
    "FrequencyResponse",
    "GearMesh",
    "Inertia",
    "ModalResult",
    "ModelError",
    "Network",
    "Shaft",
    "System",
    "Weld",
    "__version__",
    "assemble",
    "frequency_response",
    "solve_modes",
]
