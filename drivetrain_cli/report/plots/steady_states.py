"""The steady states a time-domain branch search found: the largest DOF amplitude of every
state against speed, marked by who found it (up sweep, down sweep, a fresh start)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import literal_texts, pyplot

#: marker and line style of each finder
STYLES = {"up": ("^", "-"), "down": ("v", "--")}


def steady_states_figure(result: Any, ax: Any = None) -> Any:
    """max_j |q_j| [rad, 0-peak] of every state of ``result`` (:class:`~drivetrain_cli.
    analysis.time.steady_states.SteadyStates`) against rpm or frequency [Hz]; the up and down
    sweeps joined by lines; returns the figure."""
    if ax is None:
        fig, ax = pyplot().subplots(figsize=(7.0, 4.2))
    else:
        fig = ax.figure
    by_rpm = result.base_order is not None
    x = [s.rpm if by_rpm else result.hz(s.omega) for s in result.speeds]
    for who, (marker, ls) in STYLES.items():
        pts = [
            (xi, float(np.max(st.amplitude)))
            for xi, s in zip(x, result.speeds, strict=True)
            for st in s.states
            if who in st.found_by
        ]
        if pts:
            xs, ys = zip(*pts, strict=True)
            ax.plot(xs, ys, marker=marker, ls=ls, lw=1.0, label=f"{who} sweep")
    fresh = [
        (xi, float(np.max(st.amplitude)))
        for xi, s in zip(x, result.speeds, strict=True)
        for st in s.states
        if any(f == "linear" or f.startswith("random") for f in st.found_by)
    ]
    if fresh:
        xs, ys = zip(*fresh, strict=True)
        ax.plot(xs, ys, "o", mfc="none", color="k", label="fresh starts")
    ax.set_xlabel("engine speed [rpm]" if by_rpm else "frequency [Hz]")
    ax.set_ylabel("largest amplitude [rad, 0-peak]")
    ax.set_title(
        f"{result.title}\nharmonic {result.response_harmonic} of the base", fontsize="medium"
    )
    ax.legend(fontsize="small")
    literal_texts(fig)
    fig.tight_layout()
    return fig
