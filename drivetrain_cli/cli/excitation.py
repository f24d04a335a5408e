"""`excitation`: the harmonic table of every excitation source at one speed."""

from __future__ import annotations

import math
from typing import Annotated

import typer

from ..errors import OptionError
from ..studies.engine import MAX_RPM
from .common import driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt
from .views import results_run

ExcitationRpmOpt = Annotated[
    float,
    typer.Option(
        "--rpm",
        help="speed [rpm] of the reference DOF (default the engine role)",
        show_default=False,
    ),
]
ReferenceOpt = Annotated[
    str | None,
    typer.Option("--reference", help="the DOF that turns at --rpm [default: the engine role]"),
]


def excitation(
    config: ConfigArg,
    rpm: ExcitationRpmOpt,
    reference: ReferenceOpt = None,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Excitation: every source's orders, 0-peak torque [N·m] and phase at one speed."""
    with guarded():
        if not (math.isfinite(rpm) and 0.0 < rpm <= MAX_RPM):
            raise OptionError(f"--rpm must be > 0 and at most {MAX_RPM:g} rpm, got {rpm:g}",
                              option="--rpm")  # fmt: skip
        d = driveline(config, engaged=engaged, dmf=dmf)
        result = d.excitation(rpm, reference)
        run = results_run(result, "excitation.csv", "excitation.png", not no_plots)
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf))
        finish(run.outputs, folder, run.payload, as_json, run.show)
