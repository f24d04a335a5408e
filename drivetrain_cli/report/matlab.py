"""MATLAB .mat files (scipy.io.savemat, format 5) of modes, FRFs and the state space, as bytes.

Variables (SI units; 1-D arrays are columns; names are cell arrays of char):

- modes: ``model``, ``dofs`` (n,), ``frequencies_hz`` (m,) [Hz], ``omega`` (m,) [rad/s],
  ``shapes`` (n, m) mass-normalised [rad/√(kg·m²)], ``n_rigid``, ``descriptions`` (m,),
  ``units`` (a struct naming each variable's unit).
- FRFs: ``model``, ``excitation``, ``dofs`` (r,) the response rows, ``frequencies_hz`` (f,) [Hz],
  complex ``receptance`` (r, f) [rad/(N·m)], ``mobility`` [rad/s/(N·m)], ``accelerance``
  [rad/s²/(N·m)], ``transmissibility`` [-] relative to the excitation (paper Eqs 29-32), ``units``.
- state space: ``A``, ``B``, ``C``, ``D``, ``states``, ``inputs``, ``outputs``, ``dofs``,
  ``damping``, and for a discrete model ``Ad``, ``Bd``, ``dt`` [s] (see analysis.statespace).

The 116-byte text header that savemat dates is replaced by a fixed one, so the bytes repeat
from run to run. scipy is imported on call.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._version import __version__

if TYPE_CHECKING:
    from ..analysis.frf import FrequencyResponse
    from ..analysis.modal import ModalResult
    from ..analysis.statespace import StateSpace

HEADER = 116
"""Bytes of the MAT-file 5 descriptive text (MATLAB 7.x MAT-File Format, 'Level 5 header')."""

MODE_UNITS = {
    "frequencies_hz": "Hz",
    "omega": "rad/s",
    "shapes": "rad/sqrt(kg*m^2), mass-normalised",
}
FRF_UNITS = {
    "frequencies_hz": "Hz",
    "receptance": "rad/(N*m)",
    "mobility": "rad/s/(N*m)",
    "accelerance": "rad/s^2/(N*m)",
    "transmissibility": "-",
}


def mat_bytes(variables: Mapping[str, object]) -> bytes:
    """A .mat (format 5, uncompressed) of ``variables``; sequences of str become cell arrays."""
    from scipy.io import savemat

    converted = {k: _convert(v) for k, v in variables.items()}
    buffer = io.BytesIO()
    savemat(buffer, converted, format="5", oned_as="column", do_compression=False)
    data = buffer.getvalue()
    text = f"MATLAB 5.0 MAT-file, written by drivetrain {__version__}".encode()
    return text.ljust(HEADER, b" ") + data[HEADER:]


def _convert(value: object) -> object:
    if isinstance(value, np.ndarray) and value.dtype.kind == "U":
        return value.tolist() if value.ndim == 0 else _cells(value.tolist())
    if isinstance(value, tuple | list) and all(isinstance(v, str) for v in value):
        return _cells(value)
    return value


def _cells(names: Sequence[str]) -> np.ndarray:
    cells = np.empty((len(names), 1), dtype=object)
    for k, name in enumerate(names):
        cells[k, 0] = name
    return cells


def modes_mat(modal: ModalResult) -> bytes:
    """The modes of ``modal`` as a .mat file (variables in the module docstring)."""
    return mat_bytes(
        {
            "model": modal.system.name,
            "dofs": list(modal.dofs),
            "frequencies_hz": modal.frequencies_hz,
            "omega": modal.omega,
            "shapes": modal.shapes,
            "n_rigid": modal.n_rigid,
            "descriptions": list(modal.descriptions),
            "units": MODE_UNITS,
        }
    )


def frf_mat(frf: FrequencyResponse, responses: Sequence[str] | None = None) -> bytes:
    """The FRFs of ``frf`` at ``responses`` (DOFs or nodes; default every DOF) as a .mat file."""
    names = list(responses) if responses else list(frf.dofs)
    transmissibility = frf.transmissibility()
    return mat_bytes(
        {
            "model": frf.system.name,
            "excitation": frf.excitation,
            "dofs": names,
            "frequencies_hz": frf.frequencies_hz,
            "receptance": _rows(frf, frf.receptance, names),
            "mobility": _rows(frf, frf.mobility, names),
            "accelerance": _rows(frf, frf.accelerance, names),
            "transmissibility": _rows(frf, transmissibility, names),
            "units": FRF_UNITS,
        }
    )


def _rows(frf: FrequencyResponse, quantity: np.ndarray, names: Sequence[str]) -> np.ndarray:
    return np.array([frf.response(quantity, name) for name in names])


def state_space_mat(model: StateSpace) -> bytes:
    """The state-space model as a .mat file (variables of :meth:`StateSpace.arrays`)."""
    return mat_bytes(model.arrays())
