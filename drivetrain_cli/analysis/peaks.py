"""Resonance peaks of a sampled magnitude curve."""

from __future__ import annotations

import numpy as np


def resonance_peaks(frequencies_hz: np.ndarray, magnitude: np.ndarray, top: int = 4) -> list[float]:
    """Frequencies [Hz] of the ``top`` highest interior local maxima, ascending.

    Each peak is refined by a parabola through the sample and its neighbours in log magnitude.
    """
    y = np.log(np.asarray(magnitude))
    interior = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
    best = interior[np.argsort(-y[interior])][:top]
    peaks = []
    f = np.asarray(frequencies_hz)
    for i in best:
        denom = y[i - 1] - 2 * y[i] + y[i + 1]
        shift = 0.5 * (y[i - 1] - y[i + 1]) / denom if denom != 0 else 0.0
        step = f[i + 1] - f[i] if shift > 0 else f[i] - f[i - 1]
        peaks.append(float(f[i] + shift * step))
    return sorted(peaks)
