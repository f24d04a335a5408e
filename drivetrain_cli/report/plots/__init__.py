"""All figures. matplotlib is imported here only, and only when a figure is drawn.

Each function takes computed arrays and returns a matplotlib Figure; rendering to bytes is
:func:`drivetrain_cli.report.export.figure_bytes`.
"""

from __future__ import annotations

from typing import Any


def pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend, with drivetrain's house style."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "figure.dpi": 120,
            "axes.grid": True,
            "grid.alpha": 0.3,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "legend.frameon": False,
            "font.size": 9,
        }
    )
    return plt
