"""Resonance peaks of a sampled magnitude curve."""

from __future__ import annotations

import numpy as np


def resonance_peaks(frequencies_hz: np.ndarray, magnitude: np.ndarray, top: int = 4) -> list[float]:
    """Frequencies [Hz] of the ``top`` highest interior local maxima, ascending.

    frequencies_hz, magnitude : (f,) ascending grid [Hz] and |FRF| >= 0 (any unit). Each peak is
    refined by a parabola through the sample and its neighbours in log magnitude (quadratic
    interpolation of a spectral peak; J. O. Smith, Spectral Audio Signal Processing, 2011,
    "Quadratic Interpolation of Spectral Peaks"), its vertex offset taken in samples and scaled
    by the grid step on that side. A zero magnitude (a DOF the torque does not reach) has no peak.
    """
    with np.errstate(divide="ignore"):
        y = np.log(np.asarray(magnitude, dtype=float))
    interior = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
    best = interior[np.argsort(-y[interior])][:top]
    peaks = []
    f = np.asarray(frequencies_hz)
    for i in best:
        denom = y[i - 1] - 2 * y[i] + y[i + 1]
        finite = np.isfinite(y[i - 1]) and np.isfinite(y[i + 1]) and denom != 0
        shift = 0.5 * (y[i - 1] - y[i + 1]) / denom if finite else 0.0
        step = f[i + 1] - f[i] if shift > 0 else f[i] - f[i - 1]
        peaks.append(float(f[i] + shift * step))
    return sorted(peaks)
