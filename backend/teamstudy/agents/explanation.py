"""A teammate's explanation of one decision, as tables a person can read (the researcher's replay).

An agent plug-in may set ``explain`` (agents/plugin.py): given a robot step's stored ``decision``
and ``details`` it returns :class:`ExplanationTable` s. Cells are the values as stored (numbers
stay numbers: the page rounds them for reading and keeps the exact value beside). A teammate
without the hook is explained by :func:`key_values` of its decision.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["ExplanationTable", "cell", "key_values"]


@dataclass(frozen=True)
class ExplanationTable:
    """One table: a caption, its column headers, its rows (one value per column); ``marked`` is
    the index of the row to highlight (the chosen candidate), or None."""

    caption: str
    columns: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...]
    marked: int | None = None


def cell(value: Any) -> Any:
    """A stored value as one table cell: numbers, text, booleans and None as they are, lists of
    plain values joined by commas, anything else as compact JSON."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (list, tuple)) and all(isinstance(v, (int, float, str)) for v in value):
        return ", ".join(str(v) for v in value)
    return json.dumps(value, separators=(",", ":"), ensure_ascii=False)


def key_values(values: Mapping[str, Any] | None, caption: str, *, skip: Sequence[str] = ()) -> list[ExplanationTable]:
    """``values`` as one two-column table (key, value), keys in stored order, ``skip`` left out;
    no table for an empty mapping or None."""
    rows = tuple((k, cell(v)) for k, v in (values or {}).items() if k not in skip)
    return [ExplanationTable(caption, ("", "value"), rows)] if rows else []
