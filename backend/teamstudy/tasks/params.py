"""What every task's parameter model shares: strict checking, and errors that carry their own place.

A task's ``params`` come from a researcher's YAML file. A typo there must be an error, not a
silently ignored key, and ``width: 10.7`` must not quietly become 10, so every parameter model is
strict: unknown keys are refused (``extra="forbid"``), numbers must be finite (``allow_inf_nan``
off: ``.inf`` and ``.nan`` are valid YAML floats that would crash the solver or the page), and
``strict`` refuses a float where an int belongs, a string where a number belongs, and a bool
anywhere but a bool field.

A model validator that checks several fields at once (every cell inside the grid, every tower a
permutation) can raise only one pydantic error. :func:`located_problems` packs all of its findings,
each with its own location, into that one error; the study loader unpacks them so that every
problem is reported at its own line.
"""

from __future__ import annotations

import difflib
from collections.abc import Hashable, Iterable, Sequence
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field
from pydantic_core import PydanticCustomError

__all__ = [
    "LOCATED_PROBLEMS",
    "MAX_NAME_LENGTH",
    "FiniteFloat",
    "Location",
    "Name",
    "TaskParams",
    "did_you_mean",
    "located_problems",
    "repeats",
    "unknown_key",
]

#: The pydantic error type of :func:`located_problems`.
LOCATED_PROBLEMS = "located_problems"

#: Longest goal or tower name: the database stores a trial's goal in a 100-character column, and
#: PostgreSQL refuses a longer one when the first session starts.
MAX_NAME_LENGTH = 100

Location = tuple[str | int, ...]

#: Any finite number; an int is accepted and read as a float.
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
#: A goal or tower name as a participant sees it and the data record it.
Name = Annotated[str, Field(min_length=1, max_length=MAX_NAME_LENGTH)]


class TaskParams(BaseModel):
    """The base of a task's parameter model: strict, frozen, finite, no unknown keys."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


def located_problems(problems: Sequence[tuple[Location, str]]) -> PydanticCustomError:
    """One pydantic error holding several problems, each at a location relative to the model.

    Raise it from a validator. ``ctx["problems"]`` keeps the ``(location, message)`` pairs for the
    study loader; the error's own message joins them, for anyone who only prints the error.
    """
    summary = "; ".join(
        f"{_format(loc)}: {message}" if loc else message for loc, message in problems
    )
    ctx: dict[str, Any] = {"summary": summary, "problems": [(tuple(l), m) for l, m in problems]}
    return PydanticCustomError(LOCATED_PROBLEMS, "{summary}", ctx)


def repeats(values: Iterable[Hashable]) -> list[tuple[int, int]]:
    """``(index, first index)`` of every value that repeats an earlier one in ``values``."""
    first: dict[Hashable, int] = {}
    found: list[tuple[int, int]] = []
    for i, value in enumerate(values):
        if value in first:
            found.append((i, first[value]))
        first.setdefault(value, i)
    return found


def did_you_mean(word: str, candidates: Iterable[str]) -> str | None:
    """The candidate closest to ``word`` (difflib, its default cut-off 0.6), or None."""
    close = difflib.get_close_matches(word, list(candidates), n=1)
    return close[0] if close else None


def unknown_key(key: str, known: Sequence[str], hint: str = "") -> str:
    """The message for an unknown key: the closest known key when one is close, else ``hint``
    (by default the list of known keys)."""
    close = did_you_mean(key, known)
    if close is not None:
        return f"unknown key {key!r}; did you mean {close!r}?"
    return f"unknown key {key!r}; " + (hint or f"expected one of: {', '.join(known)}")


def _format(loc: Location) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else ("." if out else "") + str(part)
    return out
