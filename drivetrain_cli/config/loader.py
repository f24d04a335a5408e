"""YAML file -> :class:`DrivetrainConfig`, with file:line on every error.

The text is parsed with the safe loader only (no Python tags). Nodes are converted by hand so
that every key's line is known, duplicate keys are caught, and alias bombs and deep nesting are
refused before they cost memory or a stack.
"""

from __future__ import annotations

import difflib
import os
import typing
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import ConfigError, ConfigErrors
from .schema import DrivetrainConfig

MAX_BYTES = 5_000_000
MAX_NODES = 200_000
MAX_DEPTH = 64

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
        if isinstance(node, yaml.MappingNode):
            out: dict[object, object] = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise self.error(key_node, path, "keys must be plain names")
                key = self.constructor.construct_object(key_node)
                if key == "<<":
                    raise self.error(key_node, path, "YAML merge keys ('<<') are not supported")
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
        return self.constructor.construct_object(node)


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
        raise _yaml_error(exc, file) from None


def _yaml_error(exc: yaml.YAMLError, file: str) -> ConfigError:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    if "\t" in problem or "tab" in problem:
        problem += " (indent with spaces, not tabs)"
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
        raise _yaml_error(exc, file) from None
    if node is None:
        raise ConfigError("the file is empty; a config is a YAML mapping", file=file, line=1)
    converter = _Converter(file)
    try:
        data = converter.convert(node)
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, file) from None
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


def _model_at(model: type[BaseModel], loc: Path_) -> type[BaseModel] | None:
    """The schema class that holds the mapping at ``loc`` (best effort, for suggestions)."""
    current: object = model
    for part in loc:
        current = _unwrap(current)
        if isinstance(current, type) and issubclass(current, BaseModel):
            field = current.model_fields.get(part)
            if field is None:
                return None
            current = field.annotation
        else:
            args = typing.get_args(current)
            if not args:
                return None
            current = args[-1]
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(tp: object) -> object:
    """Strip Optional/Annotated/list wrappers down to one class where there is one."""
    for _ in range(6):
        origin = typing.get_origin(tp)
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if (
            origin is typing.Annotated
            or origin in (list, tuple)
            or (args and origin is not dict and len(args) == 1)
        ):
            tp = args[0]
        else:
            break
    return tp


def _message(error: dict, loc: Path_) -> str:
    kind = error["type"]
    if kind == "missing":
        return "missing required value"
    if kind == "extra_forbidden":
        owner = _model_at(DrivetrainConfig, loc[:-1])
        allowed = sorted(owner.model_fields) if owner else []
        text = f"unknown key {loc[-1]!r}"
        close = difflib.get_close_matches(loc[-1], allowed, n=1)
        if close:
            text += f"; did you mean {close[0]!r}?"
        if allowed:
            text += f" Allowed: {', '.join(allowed)}"
        return text
    msg = error["msg"].removeprefix("Value error, ")
    if kind.endswith("_type") or kind.endswith("_parsing") or kind == "literal_error":
        msg += f" (got {error.get('input')!r})"
    return msg


def validate(data: object, lines: dict[Path_, int], file: str) -> DrivetrainConfig:
    """Validate plain data against the schema; every problem becomes one ConfigError."""
    try:
        return DrivetrainConfig.model_validate(data)
    except ValidationError as exc:
        errors = []
        for error in exc.errors():
            loc = tuple(str(p) for p in error["loc"] if not (isinstance(p, str) and p in _TAGS))
            errors.append(
                ConfigError(
                    _message(error, loc),
                    file=file,
                    line=_line(lines, loc),
                    field=".".join(loc) or None,
                )
            )
        if len(errors) == 1:
            raise errors[0] from None
        raise ConfigErrors(errors) from None


_TAGS = {"shaft", "mesh", "weld", "function-after", "function-before", "list[...]"}
