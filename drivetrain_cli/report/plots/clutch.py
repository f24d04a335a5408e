"""Clutch figures: stiffness and clutch-mode frequency against amplitude (Fig 9) and against
the time share, with the veerings of the tracked mode marked."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from . import LINESTYLES, literal_texts, plain_log_ticks, pyplot

if TYPE_CHECKING:
    from ...analysis.sweep import ClutchSweep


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
    is a key of ``frequency_hz`` takes that curve's colour. Stage stiffnesses are dotted lines
    named at the left, stage boundaries dash-dotted vertical lines.
    """
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
    deg = np.degrees(amplitude_rad)
    for k, (label, values) in enumerate(stiffness.items()):
        top.plot(deg, values, f"C{k}", ls=LINESTYLES[k % len(LINESTYLES)], lw=1.4, label=label)
    stiffest = max((k for _, k in stage_stiffness), default=0.0)
    for name, k in stage_stiffness:
        top.axhline(k, color="0.6", lw=0.7, ls=":")
        # the stiffest stage tops the axes (the small-amplitude curves lie on it): label below
        below = k == stiffest
        top.annotate(
            f"stage {name}: {k:g} N·m/rad",
            (0.01, k),
            xycoords=("axes fraction", "data"),
            xytext=(0, -1.5 if below else 1.5),
            textcoords="offset points",
            ha="left",
            va="top" if below else "bottom",
            fontsize=7,
            color="0.35",
        )
    colors = {}
    for k, (label, values) in enumerate(frequency_hz.items()):
        style = {"ls": LINESTYLES[k % len(LINESTYLES)], "lw": 1.4, "label": label}
        colors[label] = bottom.plot(deg, values, f"C{k}", **style)[0].get_color()
    shown = [np.degrees(a) for a in transitions_from_mean_rad if deg[0] <= np.degrees(a) <= deg[-1]]
    for ax in (top, bottom):
        for k, a in enumerate(shown):
            label = "stage boundary reached: A = |a_j − δ_m|" if k == 0 and ax is top else None
            ax.axvline(a, color="0.5", lw=0.7, ls="-.", label=label)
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
    plain_log_ticks(top.xaxis)
    top.set_xlim(float(deg[0]), float(deg[-1]))
    top.set_ylabel("effective stiffness [N·m/rad]")
    top.legend(fontsize=7, loc="center left")
    bottom.set_ylabel("clutch-mode frequency [Hz]")
    bottom.set_xlabel("relative angle amplitude A across the clutch [deg, 0-peak]")
    bottom.legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def sweep_figure(result: ClutchSweep, name: str = "") -> Any:
    """The time-share sweep's figure (:func:`.paper.sweep_figure`) with the veerings marked.

    Where the tracked clutch mode veers (MAC to the neighbouring step below the threshold, or
    its leading spring group changes; :class:`~drivetrain_cli.analysis.sweep.ClutchSweep`) the
    curve carries an open triangle and the share a dotted vertical line.
    """
    from ...analysis.mac import VEERING_MAC
    from .paper import sweep_figure as base

    fig = base(result, name=name)
    if not np.any(result.curve_veering):
        return fig
    ax = fig.axes[0]
    x = 100.0 * result.veering_shares
    for share in x:
        ax.axvline(share, color="C1", lw=0.7, ls=":")
    ax.plot(
        x,
        result.curve_hz[result.curve_veering],
        "v",
        color="C1",
        mfc="none",
        ms=7,
        ls="none",
        label=f"veering: MAC < {VEERING_MAC:g} to the next step, or the leading spring changes",
    )
    ax.legend(loc="lower left", fontsize=8)
    return fig
