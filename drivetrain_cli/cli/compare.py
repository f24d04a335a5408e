"""`compare`: two designs side by side (modes by MAC, shifts, FRF overlays, critical speeds)."""

from __future__ import annotations

from pathlib import Path

from ..errors import OptionError
from .common import Run, driveline, finish, guarded, output_folder, safe_name
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .views import results_run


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
    a, b = (
        driveline(p, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        for p in (a_path, b_path)
    )
    result = a.compare(b)
    run = results_run(
        result,
        "compare.csv",
        "compare_frf.png",
        plots,
        before=result.summary[:1],
        after=result.summary[1:],
    )
    folder = f"{safe_name(a.name)}-vs-{safe_name(b.name)}"
    return run, folder


def compare(
    a: ConfigArg,
    b: ConfigArg,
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
