"""Analyses of assembled systems. Imports numpy (and scipy where needed) only; no I/O."""

from .damping import Damping, ModalDamping, RayleighDamping, damping_ratios
from .frf import FrequencyResponse, frequency_grid, frequency_response
from .modal import ModalResult, PrecisionWarning, kinematic_ratios, rigid_body_modes, solve_modes

__all__ = [
    "Damping",
    "FrequencyResponse",
    "ModalDamping",
    "ModalResult",
    "PrecisionWarning",
    "RayleighDamping",
    "damping_ratios",
    "frequency_grid",
    "frequency_response",
    "kinematic_ratios",
    "rigid_body_modes",
    "solve_modes",
]
