"""Sections validated by a validator of their own, built when a file first has them.

Pydantic builds a model's core schema as one piece: the first validation of a
:class:`~drivetrain_cli.config.schema.DrivetrainConfig` built every section's validator,
including those of the sections the file does not have (59 ms, of which ``transmission`` 17,
``network`` 13, ``simulate`` 12, ``checks`` 10, ``engine`` 10; a ~400 ms process).
:data:`DEFERRED` in a field's ``Annotated`` metadata validates the field with a
``TypeAdapter`` of its type built on the first value it meets (once per process and type),
so a config pays only for the sections it has. The adapter's ``ValidationError`` propagates
with its locations under the field's, so every message keeps its field path; the JSON Schema
is generated from the real type by the same generator (shared ``$defs``).
"""

from __future__ import annotations

import functools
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

        return core_schema.no_info_plain_validator_function(validate, metadata={_SOURCE: source})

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
