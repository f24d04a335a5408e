"""`compare`: two designs side by side (modes by MAC, shifts, FRF overlays, critical speeds)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ..config import load
from ..report.export import Outputs, csv_bytes, figure_bytes
from .common import (
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OptionError,
    OutOpt,
    ReducedOpt,
    Run,
    damping_model,
    finish,
    frf_grid,
    guarded,
    output_folder,
    rich_console,
    safe_name,
    variant_system,
)
from .engine import engine_of, firing

DesignArg = Annotated[Path, typer.Argument(help="driveline YAML config", show_default=False)]
MAX_FRF_DOFS = 4


def compare_run(
    a_path: Path,
    b_path: Path,
    *,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    plots: bool = True,
) -> tuple[Run, str]:
    """Both designs solved alike (the same options), compared; staged outputs and a folder name."""
    from ..analysis import frequency_response, solve_modes
    from ..analysis.pairing import compare_designs

    loaded = [load(a_path), load(b_path)]
    systems = [variant_system(x, engaged=engaged, dmf=dmf, reduced=reduced) for x in loaded]
    modal = [solve_modes(s) for s in systems]
    result = compare_designs(*modal)
    engine, _ = engine_of(loaded[0])
    order = firing(engine)
    names = [x.name for x in loaded]
    if names[0] == names[1]:
        names = [f"{names[0]} (A)", f"{names[1]} (B)"]

    def side(m: Any, k: int) -> dict[str, Any]:
        f = float(m.frequencies_hz[k])
        return {"index": k, "description": m.descriptions[k], "frequency_hz": f}

    pairs = [
        {
            "a": side(modal[0], p.a),
            "b": side(modal[1], p.b),
            "mac": p.mac,
            "shift_hz": p.shift_hz,
            "shift_percent": p.shift_percent,
            "firing_rpm_a": 60.0 * p.a_hz / order,
            "firing_rpm_b": 60.0 * p.b_hz / order,
        }
        for p in result.pairs
    ]
    payload = {
        "a": names[0],
        "b": names[1],
        "shared_dofs": list(result.shared),
        "firing_order": order,
        "pairs": pairs,
        "unpaired_a": [side(modal[0], k) for k in result.unpaired_a],
        "unpaired_b": [side(modal[1], k) for k in result.unpaired_b],
    }
    outputs = Outputs()
    outputs.add(
        "compare.csv",
        csv_bytes(
            {
                "a_hz": [p["a"]["frequency_hz"] for p in pairs],
                "a_description": [p["a"]["description"] for p in pairs],
                "b_hz": [p["b"]["frequency_hz"] for p in pairs],
                "b_description": [p["b"]["description"] for p in pairs],
                "mac": [p["mac"] for p in pairs],
                "shift_hz": [p["shift_hz"] for p in pairs],
                "shift_percent": [p["shift_percent"] for p in pairs],
                "firing_rpm_a": [p["firing_rpm_a"] for p in pairs],
                "firing_rpm_b": [p["firing_rpm_b"] for p in pairs],
            }
        ),
    )
    if plots:
        from ..report.plots.frf import Curve, magnitude_figure

        grid = frf_grid(loaded[0])
        curves = []
        shown = list(result.shared[:MAX_FRF_DOFS])
        for side_k, (x, s, m) in enumerate(zip(loaded, systems, modal, strict=True)):
            excite = s.roles.get("engine") or s.dofs[0]
            frf = frequency_response(m, grid, excite, damping_model(x, None))
            for j, dof in enumerate(shown):
                magnitude = abs(frf.response(frf.mobility, dof))
                style = f"C{j}{'-' if side_k == 0 else '--'}"
                curves.append(Curve(f"{names[side_k]}: {dof}", grid, magnitude, style))
        figure = magnitude_figure(
            curves,
            "mobility |θ̇/T| [rad/s/(N·m)], 0-peak",
            f"{names[0]} (solid) vs {names[1]} (dashed): unit torque at each engine DOF",
            scale="log",
        )
        outputs.add("compare_frf.png", figure_bytes(figure))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        console.print(f"shared DOFs: {', '.join(result.shared)}")
        view = {
            f"{names[0]} [Hz]": [p["a"]["frequency_hz"] for p in pairs],
            "description A": [p["a"]["description"] for p in pairs],
            f"{names[1]} [Hz]": [p["b"]["frequency_hz"] for p in pairs],
            "description B": [p["b"]["description"] for p in pairs],
            "MAC": [p["mac"] for p in pairs],
            "shift [Hz]": [f"{p['shift_hz']:+.3f}" for p in pairs],
            "shift [%]": [f"{p['shift_percent']:+.2f}" for p in pairs],
            f"order {order:g} A [rpm]": [f"{p['firing_rpm_a']:.0f}" for p in pairs],
            f"order {order:g} B [rpm]": [f"{p['firing_rpm_b']:.0f}" for p in pairs],
        }
        console.print(table(f"{names[0]} vs {names[1]}: modes paired by MAC", view))
        for label, extra in (("A", payload["unpaired_a"]), ("B", payload["unpaired_b"])):
            if extra:
                listed = ", ".join(f"{e['frequency_hz']:.2f} Hz {e['description']}" for e in extra)
                console.print(f"only in {label}: {listed}")

    folder = f"{safe_name(loaded[0].name)}-vs-{safe_name(loaded[1].name)}"
    return Run(outputs, payload, show), folder


def compare(
    a: DesignArg,
    b: DesignArg,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Two designs side by side: modes paired by MAC, frequency shifts, FRFs, critical speeds."""
    with guarded():
        if a.resolve() == b.resolve():
            raise OptionError(f"compare needs two different configs, got {a} twice")
        run, name = compare_run(a, b, engaged=engaged, dmf=dmf, reduced=reduced, plots=not no_plots)
        folder = output_folder(out, name, "compare")
        finish(run.outputs, folder, run.payload, as_json, run.show)
