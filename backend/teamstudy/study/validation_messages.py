"""Pydantic's validation errors as the located messages a researcher reads.

Each error becomes ``(location, message)``. An unknown key names the closest known key ("did you
mean 'goal_reward'?"), computed from the field names of the model at that place; a value outside
an enum names the closest allowed value; a wrong type shows the value given. An error packed by
:func:`~teamstudy.tasks.params.located_problems` is unpacked into its problems, each at its own
location.
"""

from __future__ import annotations

import re
import types
import typing
from typing import Any, Union

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from teamstudy.tasks.params import LOCATED_PROBLEMS, Location, did_you_mean, unknown_key

__all__ = ["located_messages", "message_for"]

#: Error types whose message is clearer with the value that was given.
_SHOW_INPUT = {"int_type", "float_type", "bool_type", "string_type", "finite_number", "int_from_float",
               "float_parsing", "int_parsing", "literal_error", "greater_than", "greater_than_equal",
               "less_than", "less_than_equal", "string_pattern_mismatch", "string_too_long"}


def located_messages(exc: ValidationError, model: type[BaseModel]) -> list[tuple[Location, str]]:
    """Every error of ``exc`` (raised validating ``model``) as (location, message), unpacked."""
    out: list[tuple[Location, str]] = []
    for err in exc.errors():
        loc: Location = tuple(err["loc"])
        if err["type"] == LOCATED_PROBLEMS:
            for sub, message in err.get("ctx", {})["problems"]:
                out.append(((*loc, *sub), message))
        else:
            out.append((loc, message_for(err, model)))
    return out


def message_for(err: ErrorDetails, model: type[BaseModel]) -> str:
    """One error's message, with a suggestion or the given value where that helps."""
    loc = tuple(err["loc"])
    kind = err["type"]
    if kind == "extra_forbidden" and loc:
        known = _field_names(model, loc[:-1])
        return unknown_key(str(loc[-1]), known) if known else "unknown key"
    message = err["msg"].removeprefix("Value error, ")
    value = err.get("input")
    if kind in _SHOW_INPUT and isinstance(value, (bool, int, float, str)):
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        message += f" (got {shown})"
    if kind == "literal_error" and isinstance(value, str):
        allowed = re.findall(r"'((?:[^'\\]|\\.)*)'", str(err.get("ctx", {}).get("expected", "")))
        close = did_you_mean(value, allowed)
        if close is not None:
            message += f"; did you mean {close!r}?"
    return message


def _field_names(model: type[BaseModel], loc: Location) -> list[str]:
    """The keys the model at ``loc`` (inside ``model``) accepts; [] where that is not a model."""
    target: Any = model
    for part in loc:
        target = _unwrap(target)
        if isinstance(target, type) and issubclass(target, BaseModel) and isinstance(part, str):
            info = target.model_fields.get(part)
            if info is None:
                return []
            target = info.annotation
        elif typing.get_origin(target) in (list, tuple) and isinstance(part, int):
            args = typing.get_args(target)
            target = args[0] if args else Any
        elif typing.get_origin(target) is dict:
            target = typing.get_args(target)[1]
        else:
            return []
    target = _unwrap(target)
    if isinstance(target, type) and issubclass(target, BaseModel):
        return list(target.model_fields)
    return []


def _unwrap(target: Any) -> Any:
    """The type inside ``Annotated[...]`` and ``X | None``."""
    while True:
        origin = typing.get_origin(target)
        if origin is typing.Annotated:
            target = typing.get_args(target)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(target) if a is not type(None)]
            if len(args) != 1:
                return target
            target = args[0]
        else:
            return target
