"""Frequency-response figures: mobility, phase and transmissibility against frequency."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from . import LINESTYLES, legend_outside, literal_texts, plain_log_ticks, pyplot, wrapped

#: a frequency axis: logarithmic or linear
Scale = Literal["log", "linear"]


@dataclass(frozen=True)
class Curve:
    """One magnitude curve: frequencies [Hz] and |value| in ``unit``; style is a matplotlib fmt.

    An empty style takes the next colour and line style of the house cycle.
    """

    label: str
    frequencies_hz: np.ndarray
    magnitude: np.ndarray
    style: str = ""


def _style(k: int) -> dict[str, Any]:
    """Colour and line style of the k-th curve of the house cycle."""
    return {"color": f"C{k % 10}", "ls": LINESTYLES[k % len(LINESTYLES)]}


def frequency_axis(ax: Any, frequencies_hz: np.ndarray, scale: Scale) -> None:
    """Set ``ax``'s frequency axis [Hz] to ``scale``, spanning the grid exactly (a log axis
    from its first positive frequency, a linear one from 0 Hz when the grid nearly starts
    there)."""
    f = np.asarray(frequencies_hz, dtype=float)
    hi = float(np.max(f))
    if scale == "log":
        ax.set_xscale("log")
        plain_log_ticks(ax.xaxis)
        ax.set_xlim(float(np.min(f[f > 0.0])), hi)
    else:
        lo = float(np.min(f))
        ax.set_xlim(0.0 if lo < 0.05 * hi else lo, hi)


def magnitude_figure(
    curves: list[Curve],
    ylabel: str,
    title: str = "",
    marks_hz: tuple[float, ...] = (),
    mark_labels: tuple[str, ...] = (),
    *,
    scale: Scale,
    ax: Any = None,
) -> Any:
    """Log-magnitude against frequency [Hz] on a ``scale`` axis, with optional vertical marks.

    A mark with a label in ``mark_labels`` is named in the legend; one without is annotated
    with its frequency at the foot of the axes, away from the peaks. ``ax``: draw into this
    Axes instead of a new figure.
    """
    into = ax is not None
    fig, ax = (ax.figure, ax) if into else pyplot().subplots(figsize=(7.0, 4.2))
    for k, c in enumerate(curves):
        if c.style:
            ax.plot(c.frequencies_hz, c.magnitude, c.style, lw=1.2, label=c.label)
        else:
            ax.plot(c.frequencies_hz, c.magnitude, lw=1.2, label=c.label, **_style(k))
    ax.set_yscale("log")
    plain_log_ticks(ax.yaxis)
    if curves:
        frequency_axis(ax, curves[0].frequencies_hz, scale)
    for k, f in enumerate(marks_hz):
        label = mark_labels[k] if k < len(mark_labels) else ""
        ax.axvline(f, color="0.3", lw=0.8, ls=(0, (1, 2)), label=label or None)
        if not label:
            ax.annotate(
                f"{f:.1f} Hz",
                (f, 0.02),
                xycoords=("data", "axes fraction"),
                xytext=(-2, 0),
                textcoords="offset points",
                rotation=90,
                va="bottom",
                ha="right",
                fontsize=7,
                color="0.3",
            )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, loc="best")
    if title:
        ax.set_title(wrapped(title, fig))
    if not into:
        literal_texts(fig)
        fig.tight_layout()
    return fig


def frf_figure(
    frequencies_hz: np.ndarray,
    excitation: str,
    mobility: Mapping[str, np.ndarray],
    transmissibility: Mapping[str, np.ndarray],
    *,
    scale: Scale,
    title: str = "",
    axes: Any = None,
) -> Any:
    """Mobility magnitude (top), its phase (middle) and the motion transmissibility (bottom)
    of every response to a unit torque at ``excitation``, against frequency [Hz].

    mobility, transmissibility : response DOF → (p,) complex Y = θ̇/T [rad/s/(N·m)] and
    TR = θ̇_r/θ̇_excitation [-] (paper Eqs 31-32). A response keeps its colour and line style
    in every panel; the excitation's own transmissibility (1) is left out. ``axes``: draw into
    these instead of a new figure: three Axes, or one for the mobility magnitude alone.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if axes is not None:
        given = list(np.ravel(np.asarray(axes, dtype=object)))
        if len(given) == 1:
            return _mobility_only(given[0], f, excitation, mobility, scale, title)
        if len(given) != 3:
            raise ValueError(f"the FRF figure needs 1 or 3 axes, got {len(given)}")
        top, mid, bottom = given
        fig = top.figure
    else:
        fig, (top, mid, bottom) = pyplot().subplots(
            3,
            1,
            figsize=(8.0, 7.6),
            sharex=True,
            gridspec_kw={"height_ratios": [2.0, 1.0, 1.4]},
        )
    for k, (r, y) in enumerate(mobility.items()):
        style = _style(k)
        tr = r in transmissibility and r != excitation
        label = f"{r}: |Y_{r}{excitation}|" + (f", |TR_{r}{excitation}|" if tr else "")
        top.plot(f, np.abs(y), lw=1.2, label=label, **style)
        phase = np.degrees(np.angle(y))
        phase[1:][np.abs(np.diff(phase)) > 180.0] = np.nan  # no vertical line at a ±180° wrap
        mid.plot(f, phase, lw=1.0, **style)
        if tr:
            bottom.plot(f, np.abs(transmissibility[r]), lw=1.2, **style)
    top.set_yscale("log")
    plain_log_ticks(top.yaxis)
    top.set_ylabel("mobility |θ̇/T|\n[rad/s/(N·m)], 0-peak")
    mid.set_ylim(-185.0, 185.0)
    mid.set_yticks([-180, -90, 0, 90, 180])
    mid.set_ylabel("phase of Y [deg]")
    bottom.set_yscale("log")
    plain_log_ticks(bottom.yaxis)
    bottom.axhline(1.0, color="0.3", lw=0.7)
    bottom.set_ylabel(f"transmissibility\n|θ̇_r/θ̇_{excitation}| [-]")
    frequency_axis(bottom, f, scale)
    bottom.set_xlabel("frequency [Hz]")
    legend_outside(
        top, fontsize=7, title=f"response r (unit torque at {excitation})", title_fontsize=7
    )
    if axes is not None:
        return fig  # the caller's figure: no figure-wide title or layout
    if title:
        fig.suptitle(wrapped(title, fig))
    literal_texts(fig)
    fig.tight_layout()
    return fig


def _mobility_only(
    ax: Any,
    f: np.ndarray,
    excitation: str,
    mobility: Mapping[str, np.ndarray],
    scale: Scale,
    title: str,
) -> Any:
    """|Y| of every response on the one Axes ``ax``; returns its Figure."""
    for k, (r, y) in enumerate(mobility.items()):
        ax.plot(f, np.abs(y), lw=1.2, label=f"|Y_{r}{excitation}|", **_style(k))
    ax.set_yscale("log")
    plain_log_ticks(ax.yaxis)
    frequency_axis(ax, f, scale)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("mobility |θ̇/T| [rad/s/(N·m)], 0-peak")
    ax.legend(fontsize=7, loc="best")
    if title:
        ax.set_title(title, fontsize=9)
    return ax.figure
