"""Numeric fields of a config addressed by dotted paths, as written in the YAML.

``transmission.clutch.stiffness``, ``network.inertias.f.inertia`` (list items by their ``name``
or ``label``, or by position), ``network.couplings.headset.radii.0``, ``dmf.stiffness``. Values
are set through the schema, so a value with a unit (``"600 N*m/rad"``) is read by the field's
own quantity type and checked as the file's would be.
"""

from __future__ import annotations

import contextlib
import difflib
from collections.abc import Mapping
from typing import Any

from pydantic import ValidationError

from ..errors import DrivetrainError
from .schema import DrivetrainConfig

MODEL_SECTIONS = ("transmission", "network", "dmf")  # the sections that build M and K


class PathError(DrivetrainError):
    """A parameter path names no numeric model field, or its value is not allowed."""


Keys = tuple[str | int, ...]


def _item_key(item: object, position: int) -> str:
    if isinstance(item, dict):
        for key in ("name", "label"):
            if isinstance(item.get(key), str):
                return item[key]
    return str(position)


def _walk(data: object, path: str, keys: Keys, out: dict[str, Keys]) -> None:
    if isinstance(data, bool) or data is None:
        return
    if isinstance(data, float | int):
        out[path] = keys
    elif isinstance(data, dict):
        for k, v in data.items():
            _walk(v, f"{path}.{k}", (*keys, k), out)
    elif isinstance(data, list | tuple):
        for i, v in enumerate(data):
            _walk(v, f"{path}.{_item_key(v, i)}", (*keys, i), out)


def field_keys(config: DrivetrainConfig) -> dict[str, Keys]:
    """Every numeric field of the model sections: dotted path -> keys into ``model_dump()``."""
    data = config.model_dump()
    out: dict[str, Keys] = {}
    for section in MODEL_SECTIONS:
        if data.get(section) is not None:
            _walk(data[section], section, (section,), out)
    return out


def numeric_fields(config: DrivetrainConfig) -> dict[str, float]:
    """Every numeric model field: dotted path -> its value in SI."""
    data = config.model_dump()
    return {path: float(_get(data, keys)) for path, keys in field_keys(config).items()}


def _get(data: Any, keys: Keys) -> Any:
    for k in keys:
        data = data[k]
    return data


def _set(data: Any, keys: Keys, value: object) -> None:
    for k in keys[:-1]:
        data = data[k]
    if isinstance(data, tuple):
        raise AssertionError("tuples are converted to lists before setting")
    data[keys[-1]] = value


def _lists(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _lists(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_lists(v) for v in data]
    return data


def check_path(config: DrivetrainConfig, path: str) -> Keys:
    """The keys of ``path``, or a :class:`PathError` that names the valid paths nearest to it."""
    fields = field_keys(config)
    if path in fields:
        return fields[path]
    near = difflib.get_close_matches(path, fields, n=5, cutoff=0.5)
    head = path.rsplit(".", 1)[0]
    while head and not any(p.startswith(head + ".") for p in fields):
        head = head.rsplit(".", 1)[0] if "." in head else ""
    siblings = [p for p in fields if head and p.startswith(head + ".")][:8]
    listed = list(dict.fromkeys(near + siblings)) or list(fields)[:8]
    raise PathError(
        f"{path!r} is not a numeric field of the model (sections {', '.join(MODEL_SECTIONS)}); "
        f"nearby: {', '.join(listed)}"
    )


def with_values(config: DrivetrainConfig, values: Mapping[str, object]) -> DrivetrainConfig:
    """``config`` with each path set to its value (SI number, or text with a unit), validated."""
    data = _lists(config.model_dump())
    for path, value in values.items():
        _set(data, check_path(config, path), value)
    try:
        return DrivetrainConfig.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        shown = ", ".join(f"{p}={v}" for p, v in values.items())
        raise PathError(f"{shown}: {where}: {first['msg']}") from None


def parse_value(config: DrivetrainConfig, path: str, text: str) -> float:
    """``text`` (a number in SI or a quantity with a unit) as the SI value of field ``path``."""
    keys = check_path(config, path)
    value: object = text.strip()
    with contextlib.suppress(ValueError):
        value = float(str(value))
    return float(_get(with_values(config, {path: value}).model_dump(), keys))
