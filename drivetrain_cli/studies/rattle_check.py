"""The ``rattle`` check: a time-domain run of the check's variant and scenario, and the worst
backlash mesh's severity metric (:mod:`..analysis.time.severity`) against the limit."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..config import LoadedConfig
from ..config.simulate import Simulate
from ..errors import ModelError

if TYPE_CHECKING:
    from .variant import Variant

UNITS = {"impacts_per_cycle": "-", "impacts_per_s": "1/s", "energy_rate_w": "W",
         "impulse_rate_n": "N", "drag_ratio": "-",
         "input_acceleration_rad_s2": "rad/s²"}  # fmt: skip


def rattle_text(check: Any) -> str:
    """The label of a ``rattle`` check without a ``name:``."""
    where = f" at {check.rpm:g} rpm" if check.rpm is not None else ""
    return f"rattle {check.metric} of every mesh below {check.below:g}{where}"


def rattle_check(variants: Any, check: Any) -> Any:
    """The result of a ``rattle`` check on the variant it names (its gear and DMF)."""
    from .variant import Variant, gear

    return rattle_limit(variants.loaded, check, Variant(gear(check.engaged), bool(check.dmf)))


def rattle_limit(loaded: LoadedConfig, check: Any, variant: Variant) -> Any:
    """The :class:`~..analysis.checks.CheckResult` of one ``rattle`` check on ``variant`` (its
    gear and flywheel; the time model is never reduced): margin = limit − the largest value of
    ``check.metric`` over the backlash meshes [its unit]."""
    from ..analysis.checks import CheckResult
    from .simulate import pick_scenario, simulation_of, speeds_of, time_model
    from .variant import Variant

    spec = loaded.config.simulate or Simulate()
    name, scenario = pick_scenario(loaded, spec, check.scenario)
    speeds = speeds_of(loaded, scenario, check.rpm, 1)
    model, notes = time_model(loaded, scenario, Variant(variant.engaged, variant.dmf))
    if not model.names_b:
        raise ModelError("a rattle check needs a gear mesh with a backlash in its variant")
    run = simulation_of(loaded, model, spec, name, scenario, speeds, spec.duration, notes).runs[0]
    values = {s.mesh: float(getattr(s, check.metric)) for s in run.severity}
    worst = max(values, key=values.__getitem__)
    value, limit = values[worst], float(check.below)
    margin = limit - value
    unit = UNITS[check.metric]
    message = (
        f"{check.metric} of mesh {worst!r} ({run.rpm:g} rpm, scenario {name!r}) is {value:.4g} "
        f"{unit}, {abs(margin):.4g} {'below' if margin >= 0.0 else 'above'} the limit {limit:g}"
    )
    return CheckResult("rattle", margin >= 0.0, value, limit, margin, unit, message)
