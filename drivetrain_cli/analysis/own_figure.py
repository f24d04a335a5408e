"""The rule for results whose figure is a whole page of panels: they draw a new figure."""

from __future__ import annotations

from typing import Any

from .results import ResultsError


def new_figure_only(ax: Any, kind: str) -> None:
    """Refuse an ``ax``: this ``kind``'s figure lays out its own panels (call ``plot()``)."""
    if ax is not None:
        raise ResultsError(
            f"{kind} results draw a figure of their own layout; call plot() without ax and "
            "use the Figure it returns"
        )
