"""Sections validated by validators of their own, built when a file first has them.

Pydantic builds a model's core schema as one piece: the first validation of a
:class:`~drivetrain_cli.config.schema.DrivetrainConfig` built the validator of every section,
those the file does not have included (the whole model 59 ms in a ~400 ms process; one
adapter per section: ``transmission`` 17 ms for its FWD and RWD layouts, ``network`` 13,
``simulate`` 12, ``checks`` 10, ``engine`` 10). :data:`DEFERRED`, in a field's or a union
member's ``Annotated`` metadata, validates the value with a ``TypeAdapter`` of its type built
on the first value it meets (once per process and type, :func:`adapter`), so a file pays only
for the sections it has: the top-level schema costs 3.5 ms instead of 26-30, and the first
``load`` of configs/paper.yaml 28 ms instead of 44 (two_gear_network.yaml 26 instead of 49;
fresh processes, medians).

A value is dumped by the same adapter's serializer. Without that, pydantic-core infers the
serializer from the value's class, whose own ``__pydantic_serializer__`` is still the
placeholder of ``defer_build`` (the adapter built a schema of its own, not the class's):
pydantic 2.6-2.13 raise "'MockValSer' object cannot be converted to 'SchemaSerializer'" at
``model_dump`` (2.14 builds the class's serializer there, a second build of the section).

The adapter's ``ValidationError`` propagates with its locations under the field's, so every
message keeps its field path; values are the section models themselves; the JSON Schema is
generated from the real type by the same generator (one shared ``$defs``), byte for byte as
without the marker. ``strict=`` and ``context=`` of a validation are not passed on to the
sections (nothing in drivetrain uses them).
"""

from __future__ import annotations

import functools
import typing
from typing import Any

from pydantic import BaseModel, GetCoreSchemaHandler, GetJsonSchemaHandler, TypeAdapter
from pydantic.json_schema import GenerateJsonSchema, JsonSchemaValue
from pydantic_core import CoreSchema, core_schema

_SOURCE = "drivetrain_deferred_type"  # the real type, kept in the core schema's metadata


@functools.cache
def adapter(tp: Any) -> TypeAdapter:
    """The validator of type ``tp``, built on first use and kept for the process."""
    return TypeAdapter(tp)


class Deferred:
    """``Annotated`` marker: validate with :func:`adapter` of the annotated type, on demand."""

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> CoreSchema:
        def validate(value: object) -> object:
            return adapter(source).validate_python(value)

        def serialize(value: object, info: core_schema.SerializationInfo) -> object:
            return adapter(source).dump_python(
                value,
                mode=info.mode,
                include=info.include,
                exclude=info.exclude,
                by_alias=bool(info.by_alias),
                exclude_unset=info.exclude_unset,
                exclude_defaults=info.exclude_defaults,
                exclude_none=info.exclude_none,
                round_trip=info.round_trip,
            )

        return core_schema.no_info_plain_validator_function(
            validate,
            serialization=core_schema.plain_serializer_function_ser_schema(
                serialize, info_arg=True
            ),
            metadata={_SOURCE: source},
        )

    def __get_pydantic_json_schema__(
        self, schema: CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        real = adapter(schema["metadata"][_SOURCE]).core_schema
        # wrapped, so that the generator resolves its top-level ref as any other: a $ref
        return handler(core_schema.definitions_schema(real, []))

    def __repr__(self) -> str:
        return "DEFERRED"


DEFERRED = Deferred()


def untitled(schema: dict[str, Any], model: type[BaseModel]) -> None:
    """``json_schema_extra`` of a model with deferred fields: no field title where the real
    type brings its own (a model, or a model or null), as pydantic gives none there."""
    for name, field in model.model_fields.items():
        if DEFERRED in field.metadata and name in schema.get("properties", {}):
            real = adapter(field.annotation).core_schema
            if not GenerateJsonSchema().field_title_should_be_set(real):
                schema["properties"][name].pop("title", None)


def build_all(model: type[BaseModel]) -> None:
    """Build the validator of every deferred section of ``model`` now (its fields, and the
    members of their unions at any depth): for a process about to fork workers, which then
    inherit them instead of each building its own."""

    def walk(tp: Any) -> None:
        if DEFERRED in getattr(tp, "__metadata__", ()):
            adapter(typing.get_args(tp)[0])
        for arg in typing.get_args(tp):
            walk(arg)

    for field in model.model_fields.values():
        if DEFERRED in field.metadata:
            adapter(field.annotation)
        walk(field.annotation)
