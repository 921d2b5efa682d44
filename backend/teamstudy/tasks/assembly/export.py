"""The assembly task's own export files, built from a trial's step rows (the export alone, no
replay): ``activities.csv`` (one row per activity) and ``idle.csv`` (the human's idle intervals)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from teamstudy.tasks.assembly.measures import idle_intervals
from teamstudy.tasks.assembly.rules import Executed
from teamstudy.tasks.plugin import ExportFile

__all__ = ["ACTIVITIES", "IDLE", "activity_rows", "executed_from_steps", "idle_rows"]


def _activities(steps: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    open_: dict[str, dict[str, Any]] = {}
    for s in steps:
        verb, _, activity = str(s["action"]).partition(":")
        details = s.get("details") or {}
        if verb == "begin":
            row = {"agent": s["actor"], "activity": activity, "begin_ms": s["t_ms"], "end_ms": None,
                   "commanded_by": ("participant" if details.get("commanded") else "robot")
                   if s["actor"] == "robot" else "", "bound_violation_ms": None}
            rows.append(row)
            open_[s["actor"]] = row
        elif verb == "end" and s["actor"] in open_:
            row = open_.pop(s["actor"])
            row["end_ms"] = s["t_ms"]
            row["bound_violation_ms"] = details.get("bound_violation_ms")
    return rows


def executed_from_steps(steps: Sequence[Mapping[str, Any]]) -> list[Executed]:
    """The trial's executed activities, as its step rows record them."""
    return [Executed(r["agent"], r["activity"], r["begin_ms"], r["end_ms"]) for r in _activities(steps)]


def activity_rows(trial: Mapping[str, Any], steps: Sequence[Mapping[str, Any]]) -> list[list[Any]]:
    return [[r["agent"], r["activity"], r["begin_ms"], r["end_ms"], r["commanded_by"], r["bound_violation_ms"]]
            for r in _activities(steps)]


def idle_rows(trial: Mapping[str, Any], steps: Sequence[Mapping[str, Any]]) -> list[list[Any]]:
    executed = executed_from_steps(steps)
    ends = [e.end_ms for e in executed if e.activity.startswith("build:") and e.end_ms is not None]
    if not ends:
        return []
    return [[k, a, b, b - a] for k, (a, b) in enumerate(idle_intervals(executed, max(ends)))]


ACTIVITIES = ExportFile("activities.csv", ("agent", "activity", "begin_t_ms", "end_t_ms", "commanded_by",
                                           "bound_violation_ms"), activity_rows)
IDLE = ExportFile("idle.csv", ("interval", "begin_t_ms", "end_t_ms", "idle_ms"), idle_rows)
