"""Plausibility warnings: values a config may hold but that are probably a unit slip.

Each warning names the unit that was probably meant. Nothing here fails a load: a value in range
of its schema is allowed, only suspicious (a gear radius of 15.3 m, a mesh ratio of 1:1000).
"""

from __future__ import annotations

import functools
import types
import typing

from pydantic import BaseModel

from ..errors import ConfigWarning
from ..model import GearMesh, Network
from .quantities import Quantity
from .schema import DrivetrainConfig

# (lowest, highest) plausible SI value of a driveline quantity, and the units a bare number that
# falls outside was probably written in (unit, SI per unit), most likely first
INERTIA_RANGE = (1e-6, 1e4)  # kg·m²: a small gear wheel to a heavy flywheel
VEHICLE_INERTIA_MAX = 1e6  # kg·m²: m·r² of a 40 t truck on 0.5 m wheels is 1e4; margin 100
MAX_MESH_RATIO = 20.0
BARE: dict[str, tuple[float, float, tuple[tuple[str, float], ...]]] = {
    "length": (1e-4, 2.0, (("mm", 1e-3), ("cm", 1e-2))),
    "angle": (1e-5, 1.6, (("deg", 3.141592653589793 / 180.0),)),
    "inertia": (*INERTIA_RANGE, (("kg*mm^2", 1e-6), ("kg*cm^2", 1e-4), ("g*cm^2", 1e-7))),
}


def _quantity(metadata: typing.Iterable[object]) -> Quantity | None:
    return next((m for m in metadata if isinstance(m, Quantity)), None)


@functools.cache
def _fields(model: type[BaseModel]) -> tuple[tuple[str, Quantity | None, tuple], ...]:
    """(name, quantity marker, shape of the annotation) of a schema class's fields, read once
    per class."""
    return tuple(
        (name, _quantity(info.metadata), _shape(info.annotation))
        for name, info in model.model_fields.items()
    )


_NOTHING = ("nothing",)  # an annotation that can hold no quantity: not walked


@functools.cache
def _shape(tp: object) -> tuple:
    """The annotation ``tp`` reduced to what the walk needs: ``("quantity", q, inner)``,
    ``("union", members)``, ``("list", item)``, ``("tuple", items)``, ``("dict", value)``,
    ``("other",)`` (a model, or any value that may be one) or :data:`_NOTHING`."""
    if typing.get_origin(tp) is typing.Annotated:
        args = typing.get_args(tp)
        q = _quantity(args[1:])
        return ("quantity", q, _shape(args[0])) if q is not None else _shape(args[0])
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        members = tuple(m for a in args if a is not type(None) if (m := _shape(a)) != _NOTHING)
        return ("union", members) if members else _NOTHING
    if origin in (list, dict):
        item = _shape(args[0] if origin is list else args[1])
        return _NOTHING if item == _NOTHING else ("list" if origin is list else "dict", item)
    if origin is tuple:
        items = tuple(_shape(a) for a in args)
        return ("tuple", items) if any(i != _NOTHING for i in items) else _NOTHING
    if origin is typing.Literal or tp in (str, int, float, bool, type(None)):
        return _NOTHING
    return ("other",)  # a model, or a value that may be one: walked by its own fields


def quantity_leaves(config: BaseModel) -> dict[tuple[str, ...], tuple[Quantity, float]]:
    """Path -> (quantity marker, value) of every quantity-typed leaf of a validated config."""
    out: dict[tuple[str, ...], tuple[Quantity, float]] = {}
    _walk(("other",), config, (), out)
    return out


def _walk(shape: tuple, value: object, path: tuple[str, ...], out: dict) -> None:
    if isinstance(value, BaseModel):
        for name, q, sub_shape in _fields(type(value)):
            sub = getattr(value, name)
            if q is not None and type(sub) is float:
                out[(*path, name)] = (q, sub)
            elif sub is not None and sub_shape is not _NOTHING:
                _walk(sub_shape, sub, (*path, name), out)
        return
    kind = shape[0]
    if kind == "quantity":
        if isinstance(value, float):
            out[path] = (shape[1], value)
            return
        shape = shape[2]
        kind = shape[0]
    if kind == "union":
        for member in shape[1]:  # each alternative walks only the values of its own shape
            _walk(member, value, path, out)
    elif kind == "list" and isinstance(value, list):
        for k, v in enumerate(value):
            _walk(shape[1], v, (*path, str(k)), out)
    elif kind == "tuple" and isinstance(value, tuple):
        for k, (a, v) in enumerate(zip(shape[1], value, strict=False)):
            _walk(a, v, (*path, str(k)), out)
    elif kind == "dict" and isinstance(value, dict):
        for k, v in value.items():
            _walk(shape[1], v, (*path, str(k)), out)


def _raw(data: object, path: tuple[str, ...]) -> object:
    for part in path:
        if isinstance(data, dict):
            data = data.get(part, data.get(int(part)) if part.isdigit() else None)
        elif isinstance(data, list) and part.isdigit() and int(part) < len(data):
            data = data[int(part)]
        else:
            return None
    return data


def plausibility(
    config: DrivetrainConfig, data: object, network: Network | None
) -> list[ConfigWarning]:
    """Warnings, each with its field (the loader adds file and line)."""
    out: list[ConfigWarning] = []
    vehicle = _vehicle_fields(config)
    for path, (q, value) in quantity_leaves(config).items():
        if q.dimension not in BARE:
            continue
        field = ".".join(path)
        lo, hi, units = BARE[q.dimension]
        if lo <= value <= hi or value == 0.0:
            continue  # in range (or absent) however it was written
        raw = _raw(data, path)
        bare = isinstance(raw, int | float) and not isinstance(raw, bool)
        if q.dimension == "inertia":
            top = VEHICLE_INERTIA_MAX if field in vehicle else INERTIA_RANGE[1]
            if not INERTIA_RANGE[0] <= value <= top:
                out.append(ConfigWarning(_inertia_text(value, raw, bare, top), field=field))
            continue
        if not bare:
            continue
        meant = [f"{raw:g} {u}" for u, scale in units if lo <= value * scale <= hi]
        guess = f"; probably {meant[0]}?" if meant else ""
        out.append(
            ConfigWarning(
                f"{raw:g} (a bare number, so {value:g} {q.unit}) is implausible for a "
                f"{q.dimension.replace('_', ' ')}{guess} Write the unit",
                field=field,
            )
        )
    if network is not None:
        out += _mesh_ratios(config, network)
    return out


def _inertia_text(value: float, raw: object, bare: bool, top: float) -> str:
    where = "below" if value < INERTIA_RANGE[0] else "above"
    limit = INERTIA_RANGE[0] if value < INERTIA_RANGE[0] else top
    text = f"{value:g} kg*m^2 is {where} {limit:g} kg*m^2, implausible for a driveline part"
    lo, hi, units = BARE["inertia"]
    meant = [f"{raw:g} {u}" for u, s in units if bare and lo <= value * s <= hi]
    if meant:
        return text + f"; probably {meant[0]}?"
    return text + "; check the unit (kg*m^2 is I = m*r^2 with m in kg and r in m)"


def _vehicle_fields(config: DrivetrainConfig) -> set[str]:
    """Fields that hold the vehicle's inertia (on the ``vehicle`` role), allowed to be large."""
    if config.transmission is not None:
        return {"transmission.vehicle.inertia", "transmission.vehicle.tire_inertia"}
    if config.network is None or config.network.roles.vehicle is None:
        return set()
    names = [i.name for i in config.network.inertias]
    vehicle = config.network.roles.vehicle
    return {f"network.inertias.{names.index(vehicle)}.inertia"} if vehicle in names else set()


def _mesh_ratios(config: DrivetrainConfig, network: Network) -> list[ConfigWarning]:
    """A warning for every gear mesh whose radii differ by more than 1:20 (mm and m mixed?)."""
    out = []
    fields = _mesh_fields(config)
    for c in network.couplings:
        if not isinstance(c, GearMesh) or c.radius_a <= 0.0 or c.radius_b <= 0.0:
            continue
        ratio = c.radius_b / c.radius_a
        if 1.0 / MAX_MESH_RATIO <= ratio <= MAX_MESH_RATIO:
            continue
        large = max(c.radius_a, c.radius_b)
        out.append(
            ConfigWarning(
                f"mesh {c.name!r} has a speed ratio of 1:{max(ratio, 1 / ratio):.4g} (radii "
                f"{c.radius_a:g} m and {c.radius_b:g} m), beyond 1:{MAX_MESH_RATIO:g} for one "
                f"gear stage; probably the radii are not in the same unit ({large:g} mm?)",
                field=fields.get(c.name, "network.couplings" if config.network else "transmission"),
            )
        )
    return out


def _mesh_fields(config: DrivetrainConfig) -> dict[str, str]:
    """Mesh name -> the config field that gives its radii."""
    if config.network is not None:
        out = {}
        for k, c in enumerate(config.network.couplings):
            if c.type == "mesh":
                out[c.name or f"mesh {c.between[0]}-{c.between[1]}"] = (
                    f"network.couplings.{k}.radii"
                )
        return out
    out = {f"mesh {key}": f"transmission.gears.{key}" for key in config.transmission.gears}  # type: ignore[union-attr]
    out |= {
        "final drive": "transmission.final_drive",
        "headset": "transmission.headset",
        "mesh R1": "transmission.reverse",
        "mesh R2": "transmission.reverse",
    }
    return out
