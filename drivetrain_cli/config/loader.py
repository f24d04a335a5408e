"""YAML file -> :class:`DrivetrainConfig`, with file:line on every error.

The text is parsed with the safe loader only (no Python tags). Nodes are converted by hand so
that every key's line is known, duplicate keys are caught, and alias bombs and deep nesting are
refused before they cost memory or a stack.
"""

from __future__ import annotations

import difflib
import os
import re
import types
import typing
from pathlib import Path
from typing import TYPE_CHECKING

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import ConfigError, ConfigErrors, DrivetrainError
from .schema import DrivetrainConfig
from .template_rwd import rwd_field

if TYPE_CHECKING:
    from . import LoadedConfig

MAX_BYTES = 5_000_000
MAX_NODES = 200_000
MAX_DEPTH = 64

MAX_INT = 10**300
PLAIN_TAGS = {
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "seq", "map")
} | {"tag:yaml.org,2002:timestamp"}
MERGE_TAG = "tag:yaml.org,2002:merge"
GEAR_KEY = r"^[1-9][0-9]?$"

Path_ = tuple[str, ...]

try:  # libyaml is much faster where present
    _Loader: type = yaml.CSafeLoader
except AttributeError:  # pragma: no cover - pure-python PyYAML build
    _Loader = yaml.SafeLoader


class _Converter:
    """Walks a composed YAML node tree into plain data, recording the line of every path."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.lines: dict[Path_, int] = {}
        self.nodes = 0
        self.constructor = yaml.SafeLoader("")

    def error(self, node: yaml.Node, field: Path_, message: str) -> ConfigError:
        return ConfigError(
            message, file=self.file, line=node.start_mark.line + 1, field=".".join(field) or None
        )

    def convert(self, node: yaml.Node, path: Path_ = ()) -> object:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise self.error(
                node,
                path,
                f"the document expands to more than {MAX_NODES} values "
                "(aliases that repeat themselves?); write the values out",
            )
        if len(path) > MAX_DEPTH:
            raise self.error(node, path, f"nesting is deeper than {MAX_DEPTH} levels")
        self.lines.setdefault(path, node.start_mark.line + 1)
        self.check_tag(node, path)
        if isinstance(node, yaml.MappingNode):
            out: dict[object, object] = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise self.error(key_node, path, "keys must be plain names")
                if key_node.tag == MERGE_TAG or key_node.value == "<<":
                    raise self.error(
                        key_node, path, "YAML merge keys ('<<') are not supported; write it out"
                    )
                self.check_tag(key_node, path)
                key = self.constructor.construct_object(key_node)
                if isinstance(key, bool) or not isinstance(key, str | int):
                    raise self.error(key_node, path, f"key {key_node.value!r} is not a name")
                if key in out:
                    raise self.error(key_node, (*path, str(key)), "duplicate key")
                sub = (*path, str(key))
                self.lines[sub] = key_node.start_mark.line + 1
                out[key] = self.convert(value_node, sub)
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self.convert(v, (*path, str(i))) for i, v in enumerate(node.value)]
        value = self.constructor.construct_object(node)
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
            raise self.error(node, path, f"the number {node.value[:20]}... is too large")
        return value

    def check_tag(self, node: yaml.Node, path: Path_) -> None:
        """Refuse tags beyond plain YAML values (e.g. ``!!python/object``); they build objects."""
        if node.tag not in PLAIN_TAGS:
            shown = node.tag.replace("tag:yaml.org,2002:", "!!")
            raise self.error(
                node,
                path,
                f"YAML tag {shown!r} is not allowed: a config holds plain values "
                "(numbers, text, lists and mappings)",
            )


def _check_events(text: str, file: str) -> None:
    """Refuse deep nesting before composing (the composer recurses per level)."""
    depth = 0
    try:
        for event in yaml.parse(text, Loader=_Loader):
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth > MAX_DEPTH:
                    raise ConfigError(
                        f"nesting is deeper than {MAX_DEPTH} levels",
                        file=file,
                        line=event.start_mark.line + 1,
                    )
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, file, text) from None


def _yaml_error(exc: yaml.YAMLError, file: str, text: str = "") -> ConfigError:
    if isinstance(exc, yaml.reader.ReaderError):
        return ConfigError(
            f"character #x{exc.character:04x} is not allowed in YAML (a control character)",
            file=file,
            line=text[: exc.position].count("\n") + 1,
        )
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    if "nesting depth" in problem:  # libyaml >= 0.2.6 (PyYAML 6.0.4 wheels) stops deep nesting
        return ConfigError(
            f"nesting is deeper than {MAX_DEPTH} levels",
            file=file,
            line=mark.line + 1 if mark is not None else None,
        )
    lines = text.splitlines()
    bad_line = lines[mark.line] if mark is not None and mark.line < len(lines) else ""
    if "\t" in problem or "\t" in bad_line:
        problem += " (a tab: indent with spaces, not tabs)"
    return ConfigError(
        f"YAML syntax error: {problem}",
        file=file,
        line=mark.line + 1 if mark is not None else None,
    )


def read_text(path: Path) -> str:
    """The file's text, or a ConfigError that says why it cannot be read."""
    file = str(path)
    if not path.exists():
        raise ConfigError("no such file", file=file)
    if path.is_dir():
        raise ConfigError("is a directory, not a config file", file=file)
    size = os.path.getsize(path)
    if size > MAX_BYTES:
        raise ConfigError(
            f"file is {size} bytes; a config may be at most {MAX_BYTES} bytes", file=file
        )
    raw = path.read_bytes()
    if b"\x00" in raw:
        raise ConfigError("binary file (NUL bytes); a config is UTF-8 YAML text", file=file)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ConfigError(
            f"not UTF-8 text (byte 0x{raw[exc.start]:02x}); save the file as UTF-8",
            file=file,
            line=line,
        ) from None


def parse_yaml(text: str, file: str) -> tuple[object, dict[Path_, int]]:
    """Plain data and the line of every key path."""
    _check_events(text, file)
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, file, text) from None
    if node is None:
        raise ConfigError("the file is empty; a config is a YAML mapping", file=file, line=1)
    converter = _Converter(file)
    try:
        data = converter.convert(node)
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, file, text) from None
    if not isinstance(data, dict):
        raise ConfigError(
            f"the top level is a {type(data).__name__}; a config is a mapping of sections",
            file=file,
            line=node.start_mark.line + 1,
        )
    return data, converter.lines


def _line(lines: dict[Path_, int], loc: Path_) -> int | None:
    for cut in range(len(loc), -1, -1):
        if loc[:cut] in lines:
            return lines[loc[:cut]]
    return None


def _child(node: object, part: object) -> object:
    """The value at key or index ``part`` of plain data ``node`` (``_MISSING`` if absent)."""
    if isinstance(node, dict):
        for key in (part, str(part)):
            if key in node:
                return node[key]
        if isinstance(part, str) and part.isdigit() and int(part) in node:
            return node[int(part)]
    if isinstance(node, list) and isinstance(part, int | str) and str(part).isdigit():
        index = int(part)
        if index < len(node):
            return node[index]
    return _MISSING


_MISSING = object()


def _data_loc(data: object, loc: tuple, kind: str) -> Path_:
    """Pydantic's error location as a path in the data: union tags and internal names dropped."""
    out: list[str] = []
    node = data
    for k, part in enumerate(loc):
        child = _child(node, part)
        if child is not _MISSING:
            out.append(str(part))
            node = child
        elif k == len(loc) - 1 and kind == "missing":
            out.append(str(part))
    return tuple(out)


def _strip(tp: object) -> object:
    """``tp`` without Annotated and Optional wrappers."""
    for _ in range(8):
        origin = typing.get_origin(tp)
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if origin is typing.Annotated:
            tp = typing.get_args(tp)[0]
        elif origin in (typing.Union, types.UnionType) and len(args) == 1:
            tp = args[0]
        else:
            break
    return tp


def _pick(tp: object, node: object) -> object:
    """A union of models narrowed to the member whose ``type`` matches the data."""
    tp = _strip(tp)
    if typing.get_origin(tp) not in (typing.Union, types.UnionType):
        return tp
    models = [
        m
        for m in map(_strip, typing.get_args(tp))
        if isinstance(m, type) and issubclass(m, BaseModel)
    ]
    if isinstance(node, dict):
        for m in models:
            field = m.model_fields.get("type")
            if field is not None and node.get("type") in typing.get_args(field.annotation):
                return m
        layouts = {m: m.model_fields.get("layout") for m in models}
        for m, field in layouts.items():  # a template layout: the one named, else the default
            if (
                field is not None
                and field.is_required()
                and node.get("layout") in typing.get_args(field.annotation)
            ):
                return m
        default = [
            m for m, field in layouts.items() if field is not None and not field.is_required()
        ]
        if len(default) == 1:
            return default[0]
    return models[0] if len(models) == 1 else tp


def _model_at(loc: Path_, data: object) -> type[BaseModel] | None:
    """The schema class of the mapping at ``loc`` of the data (for 'did you mean')."""
    current: object = DrivetrainConfig
    node = data
    for part in loc:
        tp = _pick(current, node)
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            field = tp.model_fields.get(part)
            if field is None:
                return None
            current = field.annotation
        else:
            origin, args = typing.get_origin(tp), typing.get_args(tp)
            if origin is list and args:
                current = args[0]
            elif origin is dict and len(args) == 2:
                current = args[1]
            elif origin is tuple and args and part.isdigit() and int(part) < len(args):
                current = args[int(part)]
            else:
                return None
        node = _child(node, part)
    tp = _pick(current, node)
    return tp if isinstance(tp, type) and issubclass(tp, BaseModel) else None


def _suggestions(loc: Path_, data: object) -> list[str]:
    """The allowed key closest to the unknown key at ``loc``, if one is close (difflib)."""
    owner = _model_at(loc[:-1], data)
    return difflib.get_close_matches(loc[-1], sorted(owner.model_fields), n=1) if owner else []


def _message(error: dict, loc: Path_, data: object) -> str:
    kind = error["type"]
    ctx = error.get("ctx") or {}
    if kind == "missing":
        return "missing required value"
    if kind == "extra_forbidden":
        owner = _model_at(loc[:-1], data)
        allowed = sorted(owner.model_fields) if owner else []
        text = f"unknown key {loc[-1]!r}"
        close = _suggestions(loc, data)
        if close:
            text += f"; did you mean {close[0]!r}?"
        if allowed:
            text += f" Allowed: {', '.join(allowed)}"
        return text
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        expected = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        tag = ctx.get("tag")
        text = f"unknown type {tag!r}" if kind == "union_tag_invalid" else "missing 'type'"
        close = difflib.get_close_matches(str(tag), expected, n=1) if tag else []
        if close:
            text += f"; did you mean {close[0]!r}?"
        return text + f"; allowed types: {', '.join(expected)}"
    if kind == "string_pattern_mismatch":
        if loc == ("name",):
            return (
                f"{error.get('input')!r} cannot be a name: it names the output folder, so it "
                "must start with a letter, digit or '_' and hold only letters, digits, spaces "
                "and '_', '.', '+', '-'"
            )
        if ctx.get("pattern") == GEAR_KEY:
            return f"gears are numbered 1-99 (reverse is 'reverse:'), got {error.get('input')!r}"
        return f"{error.get('input')!r} is not allowed here; it must match {ctx.get('pattern')}"
    msg = error["msg"].removeprefix("Value error, ")
    if kind.endswith(("_type", "_parsing")) or kind in ("literal_error", "finite_number"):
        msg += f" (got {error.get('input')!r})"
    return msg


def validate(data: object, lines: dict[Path_, int], file: str) -> DrivetrainConfig:
    """Validate plain data against the schema; every problem becomes one ConfigError."""
    try:
        return DrivetrainConfig.model_validate(data)
    except ValidationError as exc:
        by_loc: dict[Path_, list[dict]] = {}
        for error in exc.errors():
            by_loc.setdefault(_data_loc(data, error["loc"], error["type"]), []).append(error)
        # a misspelt key is reported once, as the unknown key with its suggestion, not also as
        # the required key it was meant to be
        misspelt = {
            (*loc[:-1], close)
            for loc, found in by_loc.items()
            if any(e["type"] == "extra_forbidden" for e in found)
            for close in _suggestions(loc, data)
        }
        errors = []
        for loc, found in by_loc.items():
            if loc in misspelt and all(e["type"] == "missing" for e in found):
                continue
            # a value that fits no alternative of a union: keep the alternatives' real complaints
            if len(found) > 1:
                found = [e for e in found if not e["type"].endswith("_type")] or found
            messages = list(dict.fromkeys(_message(e, loc, data) for e in found))
            errors.append(
                ConfigError(
                    "; or ".join(messages),
                    file=file,
                    line=_line(lines, loc),
                    field=".".join(loc) or None,
                )
            )
        if len(errors) == 1:
            raise errors[0] from None
        raise ConfigErrors(errors) from None


def locate_model_error(loaded: LoadedConfig, exc: DrivetrainError) -> ConfigError:
    """A model error (found while assembling) as a ConfigError at the field that caused it."""
    message = str(exc)
    config = loaded.config
    named = re.search(r"DOF (?:named )?'([^']+)'", message)
    if named and "no DOF named" in message:
        # a name the config refers to that this model variant lacks: blame the reference
        for field, name in _references(config):
            if name == named.group(1):
                return loaded.locate(ConfigError(message, field=field))
    if config.network is not None:
        inertias = config.network.inertias
        names = [i.name for i in inertias]
        name = named.group(1) if named else None
        if name is None and "mass matrix" in message:
            smallest = min(inertias, key=lambda i: i.inertia)
            name = smallest.name
            message += f"; the smallest inertia is {name!r} ({smallest.inertia:g} kg*m^2)"
        field = "network"
        if name in names:
            field = f"network.inertias.{names.index(name)}"
            field += ".inertia" if "inertia" in message else ""
    elif named and getattr(config.transmission, "layout", "fwd") == "rwd":
        field = rwd_field(named.group(1))
    else:
        field = _template_field(named.group(1)) if named else "transmission"
    return loaded.locate(ConfigError(message, field=field))


def _references(config: DrivetrainConfig) -> list[tuple[str, str]]:
    """(field, DOF name) of every DOF name the config's analysis sections refer to."""
    out: list[tuple[str, str]] = []
    frf = config.frf
    if frf.excite:
        out.append(("frf.excite", frf.excite))
    out += [(f"frf.responses.{k}", r) for k, r in enumerate(frf.responses or [])]
    if config.rattle is not None:
        out += [
            (f"rattle.{s}", v) for s in ("engine", "gearbox") if (v := getattr(config.rattle, s))
        ]
        out += [(f"rattle.drag_torques.{g}", g) for g in config.rattle.drag_torques]
    for k, check in enumerate(config.checks):
        out += [
            (f"checks.{k}.{key}", v)
            for key in ("response", "excite")
            if isinstance(v := getattr(check, key, None), str)
        ]
    return out


_TEMPLATE_FIELDS = {
    "f": "flywheel.inertia",
    "h": "clutch.hub_inertia",
    "i": "input_shaft.inertia",
    "o": "output_shaft.inertia",
    "d": "differential.inertia",
    "jl": "axles.left.joint_inertia",
    "jr": "axles.right.joint_inertia",
    "v": "vehicle.inertia",
    "ri": "reverse.idler_inertia",
    "ir": "reverse.input_inertia",
    "or": "reverse.output_inertia",
}


def _template_field(dof: str) -> str:
    """Field of the transmission template that gives DOF ``dof`` its inertia."""
    if dof in _TEMPLATE_FIELDS:
        return f"transmission.{_TEMPLATE_FIELDS[dof]}"
    match = re.fullmatch(r"([io])([1-9][0-9]?)", dof)
    if match:
        side = "input" if match.group(1) == "i" else "output"
        return f"transmission.gears.{match.group(2)}.{side}_inertia"
    return "transmission"
