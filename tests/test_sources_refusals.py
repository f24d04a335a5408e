"""Words of a config with sources: an EV's orders figure names its DOFs, not an engine (the
run-up, refused here before, takes the sources now: tests/test_runup_sources.py)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_an_ev_orders_figure_names_its_dofs_not_an_engine() -> None:
    import drivetrain_cli as dt

    result = dt.load(ROOT / "configs/eaxle_motor_ripple.yaml").orders()
    handle = result.plot()
    texts = [ax.get_xlabel() + " " + ax.get_ylabel() for ax in handle.figure.axes]
    texts += [
        t.get_text()
        for ax in handle.figure.axes
        if ax.get_legend()
        for t in ax.get_legend().get_texts()
    ]
    assert texts and not any("engine" in t for t in texts), texts
    assert any("speed [rpm]" in t for t in texts)
