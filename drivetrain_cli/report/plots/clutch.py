"""Clutch figures: effective stiffness and clutch-mode frequency against amplitude (Fig 9)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import pyplot


def amplitude_figure(
    amplitude_rad: np.ndarray,
    stiffness: dict[str, np.ndarray],
    frequency_hz: dict[str, np.ndarray],
    stage_stiffness: list[tuple[str, float]],
    transitions_from_mean_rad: list[float],
    measured_hz: float | None = None,
    fixed_points: list[tuple[str, float, float]] | None = None,
    title: str = "",
) -> Any:
    """Stiffness (top) and clutch-mode frequency (bottom) against amplitude A [deg, log axis].

    stiffness, frequency_hz : method label → (a,) arrays [N·m/rad], [Hz].
    transitions_from_mean_rad : |a_j − δ_m| where a stage boundary is first reached [rad].
    fixed_points : (method label, A [rad], f [Hz]) of the self-consistent solutions; a label that
    is a key of ``frequency_hz`` takes that curve's colour.
    """
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
    deg = np.degrees(amplitude_rad)
    styles = ["-", "--", ":"]
    for k, (label, values) in enumerate(stiffness.items()):
        top.plot(deg, values, styles[k % 3], lw=1.4, label=label)
    for name, k in stage_stiffness:
        top.axhline(k, color="0.6", lw=0.7, ls=":")
        top.annotate(
            f"stage {name}: {k:g}",
            (1.0, k),
            xycoords=("axes fraction", "data"),
            ha="right",
            va="bottom",
            fontsize=7,
            color="0.4",
        )
    colors = {}
    for k, (label, values) in enumerate(frequency_hz.items()):
        colors[label] = bottom.plot(deg, values, styles[k % 3], lw=1.4, label=label)[0].get_color()
    for ax in (top, bottom):
        for a in transitions_from_mean_rad:
            if deg[0] <= np.degrees(a) <= deg[-1]:
                ax.axvline(np.degrees(a), color="0.5", lw=0.7, ls="-.")
    if measured_hz is not None:
        bottom.axhline(
            measured_hz, color="tab:red", lw=0.9, ls="--", label=f"measured {measured_hz:g} Hz"
        )
    for label, a, f in fixed_points or []:
        bottom.plot(
            np.degrees(a),
            f,
            "o",
            ms=7,
            mfc="none",
            color=colors.get(label),
            label=f"self-consistent, {label}",
        )
    top.set_xscale("log")
    top.set_ylabel("effective stiffness [N·m/rad]")
    top.legend(fontsize=7)
    bottom.set_ylabel("clutch-mode frequency [Hz]")
    bottom.set_xlabel("relative angle amplitude A across the clutch [deg, 0-peak]")
    bottom.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
