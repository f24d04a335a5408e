"""The figure of ``drivetrain tune``: each candidate's least normalised margin against each
varied parameter, the passing region above 0 and the best design marked."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import literal_texts, pyplot, wrapped


def tune_figure(
    values: np.ndarray, objectives: np.ndarray, paths: Sequence[str], best: int, title: str = ""
) -> Any:
    """(c, p) candidates [SI], (c,) least margin/limit [-]: one panel per parameter."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(paths), figsize=(4.2 * len(paths), 3.2), squeeze=False)
    shown = np.where(np.isfinite(objectives), objectives, np.nan) * 100.0
    for k, (ax, path) in enumerate(zip(axes.flat, paths, strict=True)):
        ax.axhspan(0.0, max(1.0, float(np.nanmax(shown, initial=1.0))), color="0.9", zorder=0)
        ax.plot(values[:, k], shown, "o", ms=4, color="C0", label="candidates")
        ax.plot(values[best, k], shown[best], "*", ms=12, color="C3", label="best")
        ax.set_xlabel(f"{path} [SI]")
        ax.set_ylabel("least margin / limit [%]")
        ax.legend(fontsize="small")
    fig.suptitle(wrapped(title, fig))
    literal_texts(fig)
    fig.tight_layout()
    return fig


def objective_figure(
    frequencies_hz: np.ndarray, magnitude: np.ndarray, peak_hz: float, peak: float, title: str = ""
) -> Any:
    """(f,) the optimum's response magnitude over the objective's band, its peak marked."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    ax.plot(frequencies_hz, magnitude, color="C0", label="optimum")
    ax.plot([peak_hz], [peak], "*", ms=12, color="C3", label="peak")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|H| (0-peak response per N·m)")
    ax.legend(fontsize="small")
    ax.set_title(wrapped(title, fig, 8.33), fontsize="small")
    literal_texts(fig)
    fig.tight_layout()
    return fig


def cases_figure(cases: Sequence[str], values: Sequence[float], unit: str, title: str = "") -> Any:
    """The optimum's metric in each case (gear, speed) [unit], one bar each."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(4.0, 0.6 * len(cases) + 2.0), 3.6))
    ax.bar(range(len(cases)), values, color="C0")
    ax.set_xticks(range(len(cases)), cases, rotation=60, ha="right", fontsize="small")
    ax.set_ylabel(f"metric at the optimum [{unit}]")
    ax.set_title(wrapped(title, fig, 8.33), fontsize="small")
    literal_texts(fig)
    fig.tight_layout()
    return fig


def pareto_figure(
    objectives: np.ndarray,
    feasible: np.ndarray,
    front: np.ndarray,
    chosen: int,
    labels: Sequence[str],
    title: str = "",
) -> Any:
    """(c, 2) every candidate's two objectives: those failing a check grey, the Pareto front
    joined in the order of the first objective, the chosen design starred."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    F = np.asarray(objectives, dtype=float)
    ax.plot(F[~feasible, 0], F[~feasible, 1], "x", ms=4, color="0.6", label="fails a check")
    ax.plot(F[feasible & ~front, 0], F[feasible & ~front, 1], "o", ms=4, color="C0",
            label="dominated")  # fmt: skip
    on = np.flatnonzero(front)
    on = on[np.argsort(F[on, 0], kind="stable")]
    ax.plot(F[on, 0], F[on, 1], "o-", ms=5, color="C1", label="Pareto front")
    ax.plot(F[chosen, 0], F[chosen, 1], "*", ms=14, color="C3", label="chosen")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.legend(fontsize="small")
    ax.set_title(wrapped(title, fig, 8.33), fontsize="small")
    literal_texts(fig)
    fig.tight_layout()
    return fig
